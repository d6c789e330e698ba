"""Numbers on their way out: JSON-ready values and the numbers of tables.

Used where results are written (the study's files, the sweep's results and cache, the
findings), so that NaN, numpy scalars and formatting are handled one way everywhere.
"""

from __future__ import annotations

import math

import numpy as np


def json_ready(value):
    """A copy JSON can store: tuples as lists, numpy scalars as Python numbers, NaN and
    infinities (no such value) as null; keys starting with ``_`` (private) are left out."""
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items() if not (isinstance(k, str) and k.startswith("_"))}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def format_number(value, digits: int = 4) -> str:
    """``digits`` significant digits, ``-`` for a missing or non-finite value (tables)."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return f"{value:.{digits}g}"
