"""uavplan.data: the sample maps ship with the package, each with its source and licence; the
gallery's scripts read them, so a downloaded script runs outside the clone; the deprecated short
module names still work, with a warning."""
from __future__ import annotations

import importlib
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import uavplan
from uavplan import data, maps

ROOT = Path(__file__).resolve().parents[1]
TESTS_DATA = Path(__file__).resolve().parent / "data"
FOLDER = Path(data.__file__).resolve().parent


def test_every_shipped_map_reads_with_its_loader():
    names = data.names()
    assert {"depot.yaml", "tb3_sandbox.yaml", "geb079.bt", "random-32-32-20.map", "room-64-64-8.map"} <= set(names)
    for name in names:
        assert data.path(name).is_file() and data.path(name).is_absolute()
    pytest.importorskip("yaml")
    pytest.importorskip("PIL")
    depot = maps.load_ros_map(data.path("depot.yaml"))
    assert depot.grid.shape == (604, 307) and depot.frame.resolution == 0.05
    room = maps.load_movingai(data.path("room-64-64-8.map"))
    assert room.shape == (64, 64) and 0 < room.mean() < 1


def test_the_shipped_scenarios_are_the_optimal_lengths_of_the_shipped_map():
    grid = maps.load_movingai(data.path("random-32-32-20.map"))
    for s in maps.load_movingai_scenarios(data.path("random-32-32-20-random-1.scen"))[::40]:
        r = uavplan.astar(grid, s.start, s.goal)
        assert abs(r.cost - s.optimal) < 10 ** -s.decimals, s


@pytest.mark.parametrize("name", ["random-32-32-20.map", "random-32-32-20-random-1.scen", "room-64-64-8.map"])
def test_the_movingai_copies_are_the_test_data_byte_for_byte(name):
    assert data.path(name).read_bytes() == (TESTS_DATA / name).read_bytes()


def test_every_shipped_file_has_its_source_and_licence():
    sources = (FOLDER / "SOURCES.md").read_text()
    for name in data.names():
        assert f"`{name}`" in sources, f"{name} is not in uavplan/data/SOURCES.md"
    named = set(re.findall(r"`(LICENSE-[\w.-]+\.txt)`", sources))
    assert named == {p.name for p in FOLDER.glob("LICENSE-*.txt")}, named
    assert "Apache License" in (FOLDER / "LICENSE-Apache-2.0.txt").read_text()


def test_a_name_that_is_not_shipped_is_refused_with_the_accepted_names():
    with pytest.raises(ValueError, match=r"name: no shipped map called 'depot\.pgmx'; accepted: .*depot\.yaml"):
        data.path("depot.pgmx")
    with pytest.raises(ValueError, match="name: no shipped map"):
        data.path("__init__.py")
    with pytest.raises(TypeError, match=r"name: expected a file name \(str\).*got PosixPath|got WindowsPath"):
        data.path(FOLDER / "depot.yaml")


def test_no_example_notebook_or_docstring_reads_a_data_folder_of_the_clone():
    texts = [*ROOT.glob("examples/*.py"), *ROOT.glob("notebooks/*.ipynb"), *ROOT.glob("docs/guide/*.md"),
             *(ROOT / "python" / "uavplan").rglob("*.py")]
    for path in texts:
        text = path.read_text(encoding="utf-8")
        assert "notebooks/data" not in text and "../tests/data" not in text, path


def test_a_downloaded_gallery_script_runs_outside_the_clone(tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("yaml")
    pytest.importorskip("PIL")
    script = tmp_path / "plot_nav2_costmap.py"
    shutil.copy(ROOT / "examples" / script.name, script)
    run = subprocess.run(
        [sys.executable, script.name], cwd=tmp_path, capture_output=True, text=True, timeout=600,
        env={"MPLBACKEND": "Agg", "PATH": "", "HOME": str(tmp_path)},
    )
    assert run.returncode == 0, run.stderr[-2000:]
    assert not (tmp_path / "notebooks").exists()


@pytest.mark.parametrize(("short", "module"), [("fusion", "uavplan.methods.fusion"), ("terrain", "uavplan.maps.terrain")])
def test_the_deprecated_short_names_warn_and_give_the_module(short, module):
    real = importlib.import_module(module)
    with pytest.warns(DeprecationWarning, match=f"uavplan.{short} is deprecated.*import {module} instead"):
        assert getattr(uavplan, short) is real
    sys.modules.pop(f"uavplan.{short}", None)
    with pytest.warns(DeprecationWarning, match=f"import {module} instead"):
        shim = importlib.import_module(f"uavplan.{short}")
    assert shim.__all__ == real.__all__
    assert all(getattr(shim, name) is getattr(real, name) for name in real.__all__)
    assert short not in uavplan.__all__
    del sys.modules[f"uavplan.{short}"]
    delattr(uavplan, short)  # the import bound the shim on the package; later lookups warn again
