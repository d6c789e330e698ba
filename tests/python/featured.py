"""The featured instance, every feature on, read from its one definition,
tests/common/featured.rs (the Rust tests, the benches and tests/win64/run.sh use the same
file): assist.type, every Real parameter and input, and the boost map, as start values.

The map is given relative to the .fmu's resources folder (where the FMU ships it), as a
host would name it; the Rust file names it relative to the repository.
"""

import pathlib
import re

SOURCE = pathlib.Path(__file__).resolve().parents[1] / "common" / "featured.rs"

_NUMBER = re.compile(r"^[0-9.eE+\-*/ ()]+$")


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


def featured_start_values() -> dict:
    """Start values (name: value) that make the featured instance, in the order set."""
    text = SOURCE.read_text()
    values = {name: int(value) for name, value in _pairs(text, "FEATURED_INTEGERS")}
    values.update(_pairs(text, "FEATURED_REALS"))
    variable = re.search(r'pub const FEATURED_MAP_VARIABLE: &str = "([^"]+)";', text).group(1)
    path = re.search(r'pub const FEATURED_MAP: &str = "resources/([^"]+)";', text).group(1)
    values[variable] = path
    return values


if __name__ == "__main__":
    # tests/win64/run.sh reads the list this way: one "name value" per line.
    for name, value in featured_start_values().items():
        print(name, repr(value) if isinstance(value, float) else value)
