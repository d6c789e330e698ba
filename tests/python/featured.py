"""The featured instance, every feature on, read from its one definition,
tests/common/featured.rs (the Rust tests, the benches and tests/win64/run.sh use the same
file): assist.type, every Real parameter and input, and the boost map, as start values,
for each place the assist acts (the column, the pinion).

The map is given relative to the .fmu's resources folder (where the FMU ships it), as a
host would name it; the Rust file names it relative to the repository.
"""

import pathlib
import re

SOURCE = pathlib.Path(__file__).resolve().parents[1] / "common" / "featured.rs"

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


if __name__ == "__main__":
    for location in locations():
        print(f"{location}:")
        for name, value in featured_start_values(location).items():
            print(f"  {name} {value!r}")
