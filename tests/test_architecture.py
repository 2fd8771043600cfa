"""The package's shape, read from its source: every import runs down the layers of docs/design.md §2,
no two modules import each other (directly or round a loop), and no module reaches for another's
private names.

The imports are read with ``ast`` from every ``.py`` file under ``basebot_plan/`` (those inside
functions too, which a lazy import hides from ``sys.modules``), so nothing is imported to check them.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "basebot_plan"

# Bottom to top. A module may import its own layer's modules (with no cycle) and any layer below.
LAYERS = (
    ("errors", "_lazy", "_version", "_checks", "_files", "geometry", "params", "field"),
    ("footprint",),
    ("robot",),
    ("motion",),
    ("shots",),
    ("drive",),
    ("routines",),
    ("outputs",),
    ("robot_code",),
    ("simulate",),
    ("compose",),
    ("tune",),
    ("bench",),
    ("cli", "__main__", ""),
)


def _module_name(path: Path) -> tuple[str, list[str]]:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        return ".".join(parts[:-1]), parts[:-1]
    return ".".join(parts), parts[:-1]


def _imports(path: Path) -> list[tuple[str, str | None, int]]:
    """``(module, name or None, line)`` for every import of this package in ``path``."""
    _, package = _module_name(path)
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if module.split(".")[0] == "basebot_plan":
                out += [(module, alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.Import):
            out += [(a.name, None, node.lineno) for a in node.names if a.name.split(".")[0] == "basebot_plan"]
    return out


def _graph() -> tuple[dict[str, set[str]], dict[str, list[tuple[str, str | None, int]]]]:
    files = {_module_name(p)[0]: p for p in PACKAGE.rglob("*.py")}
    raw = {name: _imports(path) for name, path in files.items()}
    edges: dict[str, set[str]] = {name: set() for name in files}
    for name, imports in raw.items():
        for module, imported, _ in imports:
            target = f"{module}.{imported}" if f"{module}.{imported}" in files else module
            if target != name and target in files:
                edges[name].add(target)
    return edges, raw


def _layer(module: str) -> int:
    top = module.split(".")[1] if "." in module else ""
    for i, names in enumerate(LAYERS):
        if top in names:
            return i
    raise AssertionError(f"{module} is in no layer: add its folder to LAYERS and docs/design.md §2")


def test_every_module_has_a_layer():
    edges, _ = _graph()
    for module in edges:
        _layer(module)


def test_no_import_runs_up_the_layers():
    edges, _ = _graph()
    upward = [
        f"{module} (layer {_layer(module)}) imports {target} (layer {_layer(target)})"
        for module, targets in edges.items()
        for target in targets
        if _layer(target) > _layer(module)
    ]
    assert not upward, "\n".join(sorted(upward))


def test_no_import_cycles():
    """Depth-first search for a back edge; the cycle found is printed whole."""
    edges, _ = _graph()
    state: dict[str, int] = {}
    stack: list[str] = []
    cycles = []

    def visit(module: str) -> None:
        state[module] = 1
        stack.append(module)
        for target in sorted(edges[module]):
            if state.get(target) == 1:
                cycles.append(" -> ".join(stack[stack.index(target) :] + [target]))
            elif target not in state:
                visit(target)
        stack.pop()
        state[module] = 2

    for module in sorted(edges):
        if module not in state:
            visit(module)
    assert not cycles, "\n".join(cycles)


def test_no_private_name_is_imported_from_another_module():
    """``from .x import _name`` couples two modules through a name one of them called private; a name
    shared inside the package gets a public name in its one home. Private modules (``_checks``,
    ``_files``) are the package's own helpers and are imported by their public names."""
    _, raw = _graph()
    private = [
        f"{module}:{line} imports {name} from {source}"
        for module, imports in raw.items()
        for source, name, line in imports
        if name is not None and name.startswith("_") and not name.startswith("__")
    ]
    assert not private, "\n".join(sorted(private))


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_is_over_700_lines(path):
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= 700, f"{path.relative_to(PACKAGE)} has {lines} lines: split it by job"


def test_the_checker_sees_a_planted_cycle_and_an_upward_import(tmp_path):
    """The checks above must fail on a package that breaks them: two modules importing each other,
    one of them from a lower layer."""
    package = tmp_path / "basebot_plan"
    (package / "motion").mkdir(parents=True)
    (package / "routines").mkdir()
    (package / "__init__.py").write_text("")
    (package / "motion" / "__init__.py").write_text("")
    (package / "routines" / "__init__.py").write_text("")
    (package / "motion" / "a.py").write_text("from ..routines.b import thing\n")
    (package / "routines" / "b.py").write_text("from ..motion.a import _other\nthing = 1\n")
    globals()["PACKAGE"] = package
    try:
        with pytest.raises(AssertionError, match="motion.a .*imports basebot_plan.routines.b"):
            test_no_import_runs_up_the_layers()
        with pytest.raises(
            AssertionError, match="motion.a -> basebot_plan.routines.b -> basebot_plan.motion.a"
        ):
            test_no_import_cycles()
        with pytest.raises(AssertionError, match="imports _other"):
            test_no_private_name_is_imported_from_another_module()
    finally:
        globals()["PACKAGE"] = Path(__file__).resolve().parent.parent / "basebot_plan"


def test_the_default_robot_is_resolved_once_per_public_call(monkeypatch):
    """A public entry point called without a robot builds the tuned RobotParams once and passes that
    object down: no layer below builds its own (each build checks every field's range)."""
    import numpy as np

    import basebot_plan as bp
    from basebot_plan import params

    built = []
    original = params.RobotParams.__post_init__

    def counting(self):
        built.append(self)
        original(self)

    monkeypatch.setattr(params.RobotParams, "__post_init__", counting)
    waypoints = np.array([[-40.0, -40.0, 0.0], [0.0, -20.0, 0.5], [30.0, 10.0, 1.0]])
    calls = {
        "plan_path": lambda: bp.plan_path(waypoints),
        "validate": lambda: bp.validate(bp.plan_path(waypoints)),
        "turn": lambda: bp.turn(np.zeros(3), 1.0),
        "move_to": lambda: bp.move_to(np.zeros(3), np.array([10.0, 5.0, 0.3])),
        "plan_shot": lambda: bp.plan_shot([-40.0, -40.0, 0.0]),
        "shot_feasibility": lambda: bp.shot_feasibility(np.array([-40.0, -40.0, 0.0])),
        "plan_routine": lambda: bp.plan_routine(bp.load_routine()),
    }
    for name, call in calls.items():
        built.clear()
        call()
        assert len(built) == 1, f"{name} built the default robot {len(built)} times"
