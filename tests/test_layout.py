"""The package's layout: no import cycles between its modules, the public names kept, and
matplotlib never imported with the package."""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest
import uavplan

PACKAGE = Path(uavplan.__file__).resolve().parent


def _module_name(path: Path) -> str:
    parts = ("uavplan",) + path.relative_to(PACKAGE).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path, modules: set[str]) -> set[str]:
    """The package modules ``path`` imports (anywhere but under ``if TYPE_CHECKING``)."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skipped = {
        id(n)
        for node in ast.walk(tree)
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING"
        for n in ast.walk(node)
    }
    found = set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name in modules}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            for alias in node.names:
                target = f"{source}.{alias.name}"
                if target in modules:
                    found.add(target)
                elif source in modules:
                    found.add(source)
    return found - {name}


def _graph() -> dict[str, set[str]]:
    paths = sorted(PACKAGE.rglob("*.py"))
    modules = {_module_name(p) for p in paths} | {"uavplan._core"}
    return {_module_name(p): _imports(p, modules) for p in paths}


def test_no_import_cycles():
    graph = _graph()
    state: dict[str, int] = {}

    def visit(node: str, trail: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            # A package's __init__ importing its own submodules is how packages are built; a cycle
            # must run through modules that import each other.
            if state.get(nxt) == 1:
                cycle = trail[trail.index(nxt) :] + [nxt] if nxt in trail else [node, nxt]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if state.get(nxt) is None:
                visit(nxt, trail + [nxt])
        state[node] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])


def test_the_layout_names_each_method():
    for module in ("maps.movingai", "maps.blocks", "maps.terrain", "methods.improved_astar_2d", "methods.fusion",
                   "methods.terrain_3d", "experiments.method1", "experiments.method2", "experiments.method3",
                   "plot.method1", "plot.method2", "plot.method3"):
        assert (PACKAGE / (module.replace(".", "/") + ".py")).is_file(), module


@pytest.mark.parametrize(
    "name",
    [
        "astar", "astar_many", "OccupancyGrid", "line_of_sight", "metrics.path_length", "metrics.turning_angle",
        "maps.load_movingai", "maps.load_movingai_scenarios", "maps.paper_2d", "maps.random_2d",
        "methods.traditional_2d", "methods.improved_2d", "methods.mission_3d", "methods.fusion.run_fusion",
        "maps.terrain.paper_3d", "postprocess.prune_floyd", "postprocess.bspline",
        *[f"experiments.table{n}" for n in range(1, 12)],
    ],
)
def test_public_names_are_kept(name):
    value = uavplan
    for part in name.split("."):
        value = getattr(value, part)
    assert callable(value)


def test_matplotlib_is_not_imported_with_the_package():
    code = "import sys, uavplan, uavplan.experiments, uavplan.plot; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_no_merge_conflict_markers_are_committed():
    """A merge resolved in a hurry must not leave its markers in a tracked text file."""
    root = PACKAGE.parent.parent
    listed = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True, check=False)
    if listed.returncode != 0:
        pytest.skip("not a git checkout")
    markers = ("<<<<<<< ", ">>>>>>> ")
    found = [
        f"{name}:{number}"
        for name in listed.stdout.splitlines()
        if name.endswith((".py", ".rs", ".md", ".toml", ".rst", ".pyi", ".ipynb", ".txt", ".csv", ".json", ".yaml", ".cfg"))
        and (root / name).is_file()
        for number, line in enumerate((root / name).read_text(encoding="utf-8", errors="replace").splitlines(), 1)
        if line.startswith(markers)
    ]
    assert not found, found
