"""The documentation site's sources: every public name has a place in the API reference, the
gallery has its examples, the README names the build command CI runs, and the Markdown the
site includes is there. (The site itself is built by CI with warnings as errors.)"""
from __future__ import annotations

import importlib
import inspect
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
API = ROOT / "docs" / "api"
MODULES = [
    "uavplan", "uavplan.search", "uavplan.result", "uavplan.postprocess", "uavplan.metrics",
    "uavplan.maps", "uavplan.data", "uavplan.maps.blocks", "uavplan.maps.movingai", "uavplan.maps.terrain",
    "uavplan.maps.ros", "uavplan.maps.octomap", "uavplan.maps.elevation",
    "uavplan.methods", "uavplan.methods.improved_astar_2d", "uavplan.methods.fusion",
    "uavplan.methods.terrain_3d", "uavplan.geo", "uavplan.flight", "uavplan.export",
    "uavplan.experiments", "uavplan.experiments.table", "uavplan.experiments.claims", "uavplan.experiments.paired",
    "uavplan.experiments.method1", "uavplan.experiments.method2", "uavplan.experiments.method3",
    "uavplan.experiments.mission", "uavplan.experiments.runner", "uavplan.plot",
    "uavplan.plot.path", "uavplan.plot.method1", "uavplan.plot.method2", "uavplan.plot.method3",
    "uavplan.plot.flight", "uavplan.plot.baselines", "uavplan.experiments.baselines", "uavplan.baselines",
    "uavplan.costs", "uavplan.maps.bag", "uavplan.experiments.risk", "uavplan.plot.risk",
]


def _documented() -> set[str]:
    """Every name the API pages list: autosummary entries and data directives, with their module."""
    names = set()
    for page in API.glob("*.rst"):
        module = None
        for line in page.read_text().splitlines():
            if m := re.match(r"\.\. currentmodule:: (\S+)", line):
                module = m.group(1)
            elif m := re.match(r"\.\. data:: (\S+)", line):
                names.add(f"{module}.{m.group(1)}")
            elif module and (m := re.match(r"   ([A-Za-z_][A-Za-z0-9_]*)$", line)):
                names.add(f"{module}.{m.group(1)}")
    return names


def _public(module_name: str):
    module = importlib.import_module(module_name)
    for name in getattr(module, "__all__", []):
        obj = getattr(module, name)
        if not inspect.ismodule(obj):
            yield name, obj


def test_every_public_name_is_in_the_api_reference():
    documented = _documented()
    # An object may be listed under any module that exports it (re-exports are listed once).
    listed = {}
    for full in documented:
        module, _, name = full.rpartition(".")
        try:
            listed.setdefault(id(getattr(importlib.import_module(module), name)), set()).add(full)
        except (ImportError, AttributeError):
            pytest.fail(f"the API reference lists {full}, which does not exist")
    missing = []
    for module_name in MODULES:
        for name, obj in _public(module_name):
            full = f"{module_name}.{name}"
            if full in documented:
                continue
            if (inspect.isclass(obj) or inspect.isroutine(obj)) and id(obj) in listed:
                continue
            if any(f"{m}.{name}" in documented and getattr(importlib.import_module(m), name) is obj
                   for m in MODULES if hasattr(importlib.import_module(m), name)):
                continue
            missing.append(full)
    assert not missing, f"public names missing from docs/api/*.rst: {missing}"


def test_the_gallery_has_ten_examples_drawing_with_uavplan_plot():
    scripts = sorted((ROOT / "examples").glob("plot_*.py"))
    assert len(scripts) >= 10, [s.name for s in scripts]
    for script in scripts:
        text = script.read_text()
        assert text.startswith('"""\n'), f"{script.name}: sphinx-gallery needs the title docstring first"
        assert "uavplan.plot" in text, f"{script.name} draws without uavplan.plot"


def test_ci_builds_the_site_with_the_readme_command():
    readme = (ROOT / "README.md").read_text()
    command = next(b.strip() for b in re.findall(r"```bash\n(.*?)```", readme, flags=re.DOTALL) if "sphinx-build" in b)
    assert "sphinx-build -W --keep-going -b html docs docs/_build/html" in command
    assert command in (ROOT / ".ci" / "run").read_text()
    assert "docs/_build/html/index.html" in readme


def test_the_site_includes_the_markdown_where_it_lies():
    reproduction = (ROOT / "docs" / "reproduction.md").read_text()
    assert "results/summary" in reproduction and "interpretation" in reproduction
    for page, target in (("peers.md", "peers.md"), ("shortest_path.md", "shortest_path.md"),
                         ("interrupt_latency.md", "interrupt_latency.md")):
        text = (ROOT / "docs" / "benchmarks" / page).read_text()
        assert f"{{include}} ../../benchmarks/results/{target}" in text
        assert (ROOT / "benchmarks" / "results" / target).is_file()
