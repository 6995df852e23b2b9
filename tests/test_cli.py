"""The ``uavplan`` command line: plan, reproduce, and clean errors on bad arguments."""
import sys
from pathlib import Path

import pytest
from uavplan import cli, maps
from uavplan.search import astar

MAP = Path(__file__).resolve().parent / "data" / "random-32-32-20.map"


def test_plan_prints_the_optimal_cost(capsys):
    assert cli.main(["plan", str(MAP), "--start", "0,0", "--goal", "31,31"]) == 0
    out = capsys.readouterr().out
    cost = astar(maps.load_movingai(MAP), (0, 0), (31, 31)).cost
    assert "status:     found" in out
    assert f"cost:       {cost:.6f}" in out
    assert "algorithm:  jps" in out
    assert cli.main(["plan", str(MAP), "--start", "0,0", "--goal", "31,31", "--heuristic", "zero"]) == 0
    out = capsys.readouterr().out
    assert "algorithm:  astar" in out and f"cost:       {cost:.6f}" in out


def test_plan_reports_no_path_with_exit_code_1(tmp_path, capsys):
    import numpy as np

    grid = np.zeros((5, 5), dtype=bool)
    grid[2, :] = True
    path = tmp_path / "wall.npy"
    np.save(path, grid)
    assert cli.main(["plan", str(path), "--start", "0,0", "--goal", "4,4"]) == 1
    assert "status:     no_path" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["plan", str(MAP), "--start", "0,0", "--goal", "99,31"], "goal"),
        (["plan", "missing.map", "--start", "0,0", "--goal", "1,1"], "No such file"),
        (["reproduce", "--tables", "12"], "tables"),
    ],
)
def test_bad_arguments_exit_2_with_a_message(argv, message, capsys):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"uavplan {argv[0]}: error:") and message in err


@pytest.mark.parametrize("start", ["0,a", "1", "1,2,3,4"])
def test_malformed_cells_are_usage_errors(start, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["plan", str(MAP), "--start", start, "--goal", "1,1"])
    assert exc.value.code == 2
    assert "--start" in capsys.readouterr().err


def test_reproduce_writes_tables_and_figures(tmp_path, capsys):
    assert cli.main(["reproduce", "--tables", "1,5", "--out", str(tmp_path), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "**Table 1" in out and "**Table 5" in out
    assert {"table1.csv", "table1_five_directions.png", "table5.csv"} <= {p.name for p in tmp_path.iterdir()}


def test_reproduce_without_matplotlib_says_what_to_install(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert cli.main(["reproduce", "--tables", "1", "--out", str(tmp_path / "r")]) == 2
    assert "uavplan[reproduce]" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()
