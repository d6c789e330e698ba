"""The featured instance, every feature on, read from its one definition,
tests/common/featured.rs (the Rust tests, the benches and tests/win64/run.sh use the same
file): assist.type, every Real parameter and input, and the boost map, as start values,
for each place the assist acts (the column, the pinion); and the steer-by-wire variant,
the preset featured.rs names, read from modelDescription/presets.rs.

The map is given relative to the .fmu's resources folder (where the FMU ships it), as a
host would name it; the Rust file names it relative to the repository.
"""

import pathlib
import re

SOURCE = pathlib.Path(__file__).resolve().parents[1] / "common" / "featured.rs"
PRESETS = pathlib.Path(__file__).resolve().parents[2] / "modelDescription" / "presets.rs"

_NUMBER = re.compile(r"^[0-9.eE+\-*/ ()]+$")


def _source() -> str:
    """featured.rs without its // comments (which may hold parentheses and quotes)."""
    return re.sub(r"//[^\n]*", "", SOURCE.read_text())


def _pairs(text: str, constant: str):
    """The (name, value) pairs of the Rust array constant `constant`."""
    match = re.search(rf"pub const {constant}: \[\(&str, \w+\); (\d+)\] = \[(.*?)\];", text, re.S)
    assert match, f"{SOURCE} has no {constant}"
    pairs = re.findall(r'\(\s*"([\w.]+)"\s*,\s*([^)]+?)\s*\)', match.group(2))
    assert len(pairs) == int(match.group(1)), f"{constant}: {len(pairs)} pairs read, {match.group(1)} declared"
    for name, value in pairs:
        assert _NUMBER.match(value), f"{constant}: {name} = {value} is not a number"
    # The values are Rust literals and their arithmetic (80.0 / 3.6), evaluated the same way.
    return [(name, eval(value, {"__builtins__": {}})) for name, value in pairs]


def locations(text=None):
    """Where the featured instance's assist acts: {name: (assist.type, map relative to the
    .fmu's resources)}, the column first."""
    text = text or _source()
    match = re.search(r"pub const FEATURED_LOCATIONS: \[\(&str, i32, &str\); (\d+)\] = \[(.*?)\];", text, re.S)
    assert match, f"{SOURCE} has no FEATURED_LOCATIONS"
    found = re.findall(r'\(\s*"(\w+)"\s*,\s*(\d+)\s*,\s*"resources/([^"]+)"\s*\)', match.group(2))
    assert len(found) == int(match.group(1)), f"FEATURED_LOCATIONS: {len(found)} read, {match.group(1)} declared"
    return {name: (int(assist_type), path) for name, assist_type, path in found}


def featured_start_values(location: str = "column") -> dict:
    """Start values (name: value) that make the featured instance with its assist at
    `location` ("column", "pinion"), in the order set."""
    text = _source()
    assist_type, path = locations(text)[location]
    variable = lambda constant: re.search(rf'pub const {constant}: &str = "([^"]+)";', text).group(1)
    values = {variable("FEATURED_TYPE_VARIABLE"): assist_type}
    values.update(_pairs(text, "FEATURED_REALS"))
    values[variable("FEATURED_MAP_VARIABLE")] = path
    return values


def _list(text: str, where: str):
    """The (name, value) pairs of the `&[("name", value), ...]` list that opens `where`."""
    match = re.match(r"\s*&\[(.*?)\]", text[where:], re.S) if isinstance(where, int) else None
    assert match, f"{PRESETS}: no list at {where}"
    pairs = re.findall(r'\(\s*"([\w.]+)"\s*,\s*([^)]+?)\s*\)', match.group(1))
    for name, value in pairs:
        assert _NUMBER.match(value), f"{PRESETS}: {name} = {value} is not a number"
    return [(name, eval(value, {"__builtins__": {}})) for name, value in pairs]


def by_wire_preset() -> str:
    """The name of the steer-by-wire variant's preset (featured.rs's BY_WIRE_PRESET)."""
    return re.search(r'pub const BY_WIRE_PRESET: &str = "([^"]+)";', _source()).group(1)


def by_wire_clutch_time() -> float:
    """When the clutched steer-by-wire variant closes sbw.clutch (s)."""
    return float(re.search(r"pub const BY_WIRE_CLUTCH_TIME: f64 = ([0-9.eE+-]+);", _source()).group(1))


def by_wire_start_values() -> dict:
    """Start values (name: value) that make the steer-by-wire variant: the preset's own
    values, then the EPS car's it shares (modelDescription/presets.rs's Preset::values),
    and its boost map relative to the .fmu's resources."""
    text = re.sub(r"//[^\n]*", "", PRESETS.read_text())
    name = by_wire_preset()
    shared = _list(text, text.index("=", text.index("const EPS_CAR")) + 1)
    start = text.index(f'name: "{name}"')
    end = text.find("Preset {", start)
    block = text[start:end if end > 0 else len(text)]
    own = _list(block, block.index("own:") + len("own:"))
    eps = re.search(r"eps:\s*(true|false)", block).group(1) == "true"
    values = dict(own)
    if eps:
        values.update((n, v) for n, v in shared if n not in values)
    integers = re.search(r"pub const BY_WIRE_INTEGERS: \[&str; \d+\] = \[(.*?)\];", _source(), re.S).group(1)
    for n in re.findall(r'"([\w.]+)"', integers):
        if n in values:
            values[n] = int(values[n])
    map_match = re.search(r'map:\s*Some\("([^"]+)"\)', block)
    if map_match:
        values["assist.boostTable"] = map_match.group(1)
    return values


# The clutched steer-by-wire variant's name.
CLUTCHED = f"{by_wire_preset()}-clutched"


def clutch_time(label: str):
    """When the variant `label` closes sbw.clutch mid-run (s), or None."""
    return by_wire_clutch_time() if label == CLUTCHED else None


def with_clutch(label: str, signal=None, stop_time=None):
    """fmpy's input table `signal` (a structured array with "time" first, or None), with an
    Integer column sbw.clutch that closes at the variant's clutch time when the variant
    `label` does (two rows at that time: fmpy makes it an event); `signal` itself else."""
    import numpy as np

    at = clutch_time(label)
    if at is None:
        return signal
    names = [] if signal is None else [n for n in signal.dtype.names if n != "time"]
    end = stop_time if signal is None else max(signal["time"][-1], stop_time or 0.0)
    times = sorted({0.0, at, end, *([] if signal is None else signal["time"].tolist())})
    rows = []
    for t in times:
        # The Reals as fmpy interpolates them (linearly between rows).
        reals = [] if signal is None else [float(np.interp(t, signal["time"], signal[n])) for n in names]
        if t == at:
            rows.append((t, *reals, 0))
        rows.append((t, *reals, int(t >= at)))
    dtype = [("time", np.float64), *[(n, np.float64) for n in names], ("sbw.clutch", np.int32)]
    return np.array(rows, dtype=dtype)


if __name__ == "__main__":
    print(f"{by_wire_preset()}: {by_wire_start_values()}")
    for location in locations():
        print(f"{location}:")
        for name, value in featured_start_values(location).items():
            print(f"  {name} {value!r}")
