"""Units at the edges: SI inside every function and record, these conversions only where a
person reads or types a number (command-line arguments, tables, figure labels).

``to_display(value, unit)`` turns an SI value with its SI unit into the unit people quote
(km/h, deg, deg/s, ...); :data:`DISPLAY` is the table it uses.
"""

from __future__ import annotations

import math

GRAVITY = 9.80665
"""Standard gravity g, m/s^2 (for indices quoted in g)."""

KMH = 1.0 / 3.6
"""One km/h in m/s."""

DEG = math.pi / 180.0
"""One degree in rad."""


def from_kmh(speed_kmh: float) -> float:
    """km/h -> m/s."""
    return speed_kmh * KMH


def to_kmh(speed: float) -> float:
    """m/s -> km/h."""
    return speed / KMH


DISPLAY = {
    "m/s": ("km/h", 1.0 / KMH),
    "rad": ("deg", 1.0 / DEG),
    "rad/s": ("deg/s", 1.0 / DEG),
    "rad/(m/s^2)": ("deg/(m/s^2)", 1.0 / DEG),
    "rad/g": ("deg/g", 1.0 / DEG),
    "(m/s^2)/rad": ("(m/s^2)/100deg", 100.0 * DEG),
}
"""SI unit -> (display unit, factor): display value = factor * SI value."""


def to_display(value: float, unit: str) -> tuple[float, str]:
    """``(value, unit)`` in the unit people quote; units without an entry pass unchanged."""
    display, factor = DISPLAY.get(unit, (unit, 1.0))
    return value * factor, display


def round_degrees(angle_deg: float) -> float:
    """A design angle (deg) rounded to 1e-9 deg, so that 0.1 + 0.2 and 0.3 name the same design
    (sweep keys and tables; -0.0 becomes 0.0)."""
    return round(float(angle_deg), 9) + 0.0
