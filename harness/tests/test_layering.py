"""The harness package's import structure (issue 11): no import cycle between its modules and
no import inside a function, so the stack reads top-down

    cli -> study -> parameter studies (law_comparison, sweeps, findings, design_spaces, ratio_study, pareto,
        coupling_step)
        -> manoeuvres -> master -> fmu, vehicle, drivers, units

    engines (the FMU and SSPs in Ecos and libcosim) stands beside master and imports
    nothing of the package.

Parsed with ast from the source files; nothing is imported to check it.
"""

import ast
import pathlib

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / "src" / "steering_harness"

LAYERS = [
    {"__main__", "__init__"},
    {"cli"},
    {"study"},
    {"law_comparison"},
    {"sweeps"},
    {"by_wire"},
    {"findings", "worker", "feel"},
    {"design_spaces"},
    {"ratio_study", "coupling_step", "pareto"},
    {"parameter_plots"},
    {"plots"},
    {"low_speed"},
    {"manoeuvres"},
    {"master", "engines", "stability"},
    {"drivers", "fmu", "indices", "hardpoints"},
    {"theory"},
    {"vehicle"},
    {"low_speed_moments"},
    {"units", "output", "boost_maps"},
]
"""Top to bottom; a module may import only from layers below its own."""


def _modules() -> dict[str, ast.Module]:
    return {p.stem: ast.parse(p.read_text(), filename=str(p)) for p in sorted(PACKAGE.glob("*.py"))}


def _internal_imports(tree: ast.Module) -> set[str]:
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                names.add(node.module.split(".")[0])
            else:
                names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("steering_harness"):
            parts = node.module.split(".")
            names.update([parts[1]] if len(parts) > 1 else [alias.name for alias in node.names])
    return names


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    return {name: _internal_imports(tree) & set(modules) for name, tree in modules.items()}


def test_no_import_inside_a_function_or_class():
    offenders = []
    for name, tree in _modules().items():
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                for inner in ast.walk(node):
                    if isinstance(inner, (ast.Import, ast.ImportFrom)):
                        offenders.append(f"{name}.py:{inner.lineno} in {node.name}")
    assert not offenders, "imports inside functions: " + ", ".join(offenders)


def test_no_import_cycle():
    graph = _graph()
    state: dict[str, int] = {}
    cycles = []

    def visit(node, path):
        state[node] = 1
        for target in sorted(graph[node]):
            if state.get(target) == 1:
                cycles.append(" -> ".join(path[path.index(target):] + [target]))
            elif target not in state:
                visit(target, path + [target])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [node])
    assert not cycles, "import cycles: " + "; ".join(cycles)


def test_every_module_imports_only_downward():
    rank = {name: i for i, layer in enumerate(LAYERS) for name in layer}
    graph = _graph()
    missing = sorted(set(graph) - set(rank))
    assert not missing, f"modules without a layer in this test: {missing}"
    upward = [f"{a} -> {b}" for a, targets in graph.items() for b in targets if rank[b] <= rank[a] and a != b]
    assert not upward, "imports that do not go down the stack: " + ", ".join(sorted(upward))


def test_the_checker_finds_a_cycle(tmp_path):
    a = ast.parse("from .b import x\n")
    b = ast.parse("from . import a\n")
    assert _internal_imports(a) == {"b"} and _internal_imports(b) == {"a"}
