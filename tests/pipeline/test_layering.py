"""The library's layers (docs/design.md): a module imports only from its own package or from a
lower layer, and no two modules import each other, directly or around a loop. Imports are read
from the source (function-level and type-checking imports included), not executed."""

from __future__ import annotations

import ast
from pathlib import Path

from pipeline.paths import PROJECT_ROOT

# Lowest first. A unit is a package under pipeline/ or a top-level module of it, or a module
# placed below its package (``config.record``).
LAYERS: list[set[str]] = [
    {"pipeline", "errors"},  # the package and its error type
    # plain helpers (config.record: a config as plain containers, imports nothing of ours)
    {"paths", "checks", "spatial", "native_logs", "config.record"},
    {"robot", "task", "artifacts", "metrics"},  # the robot, the task as data, file formats
    {"sim"},  # scenes and the simulated environment
    {"dataset"},  # recorded episodes rendered into datasets (the render config, the writer)
    {"control"},  # controllers on the simulation
    {"skills", "sources"},  # source demonstrations and their skill annotation
    {"hoi", "generate"},  # the generators: key-action DiT, MimicGen-style generation
    # policies trained on the generated datasets (their text encoders are hoi's); the physics
    # tracker of reference motions (the object's BPS code and shape are hoi's)
    {"policy", "tracker"},
    {"evaluate"},  # closed-loop rollouts of any policy (generation's initial states, the controller)
    {"report"},  # tables and figures from every stage's metrics files
    {"config"},  # the root schema that gathers every package's config
]
LAYER = {unit: i for i, units in enumerate(LAYERS) for unit in units}
PIPELINE = PROJECT_ROOT / "pipeline"


def _module(path: Path) -> str:
    parts = path.relative_to(PROJECT_ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _unit(module: str) -> str:
    parts = module.split(".")
    if ".".join(parts[1:3]) in LAYER:
        return ".".join(parts[1:3])
    return parts[1] if len(parts) > 1 else "pipeline"


def _imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "pipeline":
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}  # `from pipeline.hoi import rotation`
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.split(".")[0] == "pipeline"}
    return out


def _graph() -> dict[str, set[str]]:
    files = {_module(p): p for p in PIPELINE.rglob("*.py")}
    return {m: {i for i in _imports(p) if i in files and i != m} for m, p in files.items()}


def test_every_unit_has_a_layer():
    units = {_unit(m) for m in _graph()}
    assert units <= set(LAYER), f"give these a layer in {__name__}: {sorted(units - set(LAYER))}"


def test_no_module_imports_a_higher_layer_or_a_peer():
    wrong = []
    for module, targets in _graph().items():
        src = _unit(module)
        for target in targets:
            dst = _unit(target)
            if dst != src and LAYER[dst] >= LAYER[src]:
                wrong.append(f"{module} (layer {LAYER[src]}) imports {target} (layer {LAYER[dst]})")
    assert not wrong, "\n".join(sorted(wrong))


def test_no_import_cycles():
    graph = _graph()
    # Packages import their own __init__ implicitly; a module importing its package's
    # __init__ is not a cycle unless __init__ imports it back, which the walk below sees.
    state: dict[str, int] = {}
    cycles = []

    def visit(m: str, stack: list[str]) -> None:
        state[m] = 1
        for t in sorted(graph[m]):
            if state.get(t) == 1:
                cycles.append(" -> ".join([*stack[stack.index(t) :], t]))
            elif t not in state:
                visit(t, [*stack, t])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    assert not cycles, "\n".join(cycles)


def test_the_walk_reads_the_imports():
    """The walk reads the imports the tests rely on (a guard against a walk that finds none)."""
    graph = _graph()
    assert "pipeline.spatial" in graph["pipeline.robot.observation"]
    assert "pipeline.hoi.query" in graph["pipeline.hoi.retrieval"]
    assert "pipeline.hoi.generator" not in graph["pipeline.hoi.retrieval"]
    assert "pipeline.task.dag" in graph["pipeline.task.predicates"]
