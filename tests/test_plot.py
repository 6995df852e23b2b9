"""uavplan.plot: what the figures draw, read back from matplotlib's artists (Agg backend)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
import uavplan
from uavplan.methods import fusion
from uavplan.maps import paper_2d
from uavplan.methods import improved_2d
from uavplan.plot import method2, plot_path


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def flights() -> tuple[np.ndarray, list[fusion.FusionResult]]:
    """Seeded flights with three moving obstacles each on the 20x20 complex map."""
    grid, start, goal = paper_2d(20, "complex")
    scenarios, seeds = fusion.random_scenarios(grid, start, goal, 4, 3, 5)
    return grid, [fusion.run_fusion(grid, start, goal, s, seed=seed) for s, seed in zip(scenarios, seeds)]


def path_lines(ax) -> list:
    return [line for line in ax.lines if line.get_label() == "path"]


def legend_texts(ax) -> list[str]:
    legend = ax.get_legend()
    assert legend is not None
    return [t.get_text() for t in legend.get_texts()]


# --- plot_path ------------------------------------------------------------------------------


def test_plot_path_draws_an_astar_path_exactly() -> None:
    grid, start, goal = paper_2d(20, "simple")
    result = uavplan.astar(grid, start, goal)
    assert result.found and result.path.dtype.kind == "i"
    ax = plot_path(grid, result)
    (line,) = path_lines(ax)
    np.testing.assert_array_equal(line.get_xydata(), result.path)
    labels = {line.get_label(): line.get_xydata() for line in ax.lines}
    np.testing.assert_array_equal(labels["start"], [start])
    np.testing.assert_array_equal(labels["goal"], [goal])
    np.testing.assert_array_equal(ax.images[0].get_array(), (np.asarray(grid) != 0).T)
    assert ax.get_xlabel() and ax.get_ylabel()


@pytest.mark.parametrize("kind", ["method1", "fusion", "array"])
def test_plot_path_reads_any_result_and_arrays(kind: str) -> None:
    grid, start, goal = paper_2d(20, "complex")
    value = {
        "method1": lambda: improved_2d(grid, start, goal),
        "fusion": lambda: fusion.run_fusion(grid, start, goal, 2, seed=3),
        "array": lambda: np.array([[0.0, 0.0], [4.5, 2.0], [7.0, 7.0]]),
    }[kind]()
    expected = getattr(value, "path", value)
    assert len(expected) > 1
    (line,) = path_lines(plot_path(grid, value))
    np.testing.assert_allclose(line.get_xydata(), expected)


def test_plot_path_draws_a_movingai_map_as_its_file_shows_it(tmp_path) -> None:
    from uavplan.maps import load_movingai

    text = "type octile\nheight 3\nwidth 4\nmap\n@...\n....\n...@\n"
    (tmp_path / "m.map").write_text(text)
    grid = load_movingai(tmp_path / "m.map")
    assert grid[0, 0] and grid[3, 2]  # the file's first row is y = 0
    down = plot_path(grid, [[1.0, 0.0], [2.0, 2.0]], y_axis="down")
    bottom, top = down.get_ylim()
    assert bottom > top  # y = 0 at the top, as in the file
    image = down.images[0]
    assert image.origin == "upper"
    np.testing.assert_array_equal(image.get_array(), grid.T)  # row y of the image is file row y
    up = plot_path(grid, [[1.0, 0.0]])
    assert up.images[0].origin == "lower" and up.get_ylim()[0] < up.get_ylim()[1]
    with pytest.raises(ValueError, match="y_axis"):
        plot_path(grid, [[1.0, 0.0]], y_axis="north")


def test_plot_path_without_a_path_draws_only_the_grid() -> None:
    grid = np.zeros((6, 5), dtype=bool)
    grid[3, :] = True
    result = uavplan.astar(grid, (0, 0), (5, 4))
    assert result.status == "no_path"
    ax = plot_path(grid, result)
    assert len(ax.images) == 1
    np.testing.assert_array_equal(ax.images[0].get_array(), grid.T)
    assert len(ax.lines) == 0


def test_plot_path_rejects_a_3d_grid() -> None:
    with pytest.raises(ValueError, match="grid: .*2D"):
        plot_path(np.zeros((4, 4, 4), dtype=bool), np.zeros((0, 3)))


def test_plot_path_rejects_a_3d_path() -> None:
    with pytest.raises(ValueError, match=r"result_or_path: .*\(4, 3\)"):
        plot_path(np.zeros((4, 4), dtype=bool), np.zeros((4, 3)))


# --- method 2 figures -------------------------------------------------------------------------


def test_flight_figure_names_its_axes_ends_and_obstacles(flights) -> None:
    grid, results = flights
    result = results[0]
    _, ax = plt.subplots()
    method2.draw_flight(ax, grid, result)
    assert "x" in ax.get_xlabel() and "cells" in ax.get_xlabel()
    assert "y" in ax.get_ylabel() and "cells" in ax.get_ylabel()
    texts = legend_texts(ax)
    assert "start" in texts and "goal" in texts
    assert "UAV path" in texts and "optimised global path" in texts
    for k, obstacle in enumerate(result.obstacles, 1):
        assert any(t.startswith(f"obstacle {k} ({obstacle.kind}") for t in texts), texts
    # Each obstacle's trail is its recorded track.
    for k in range(len(result.obstacles)):
        (trail,) = [line for line in ax.lines if line.get_label().startswith(f"obstacle {k + 1} ")]
        np.testing.assert_allclose(trail.get_xydata(), result.obstacle_positions[:, k])
    ends = {line.get_label(): line.get_xydata() for line in ax.lines}
    np.testing.assert_allclose(ends["start"], result.path[:1])
    np.testing.assert_allclose(ends["goal"], result.plan.grid_path[-1:])


def test_maps_figure_labels_every_panel() -> None:
    grid, start, goal = paper_2d(20, "simple")
    flight = fusion.run_fusion(grid, start, goal)
    improved = uavplan.astar(grid, start, goal).path.astype(float)
    fig = method2.maps_figure([("a", grid, improved, flight), ("b", grid, improved, flight)], title="t")
    panels = [ax for ax in fig.axes if ax.axison]
    assert len(panels) == 2
    for ax in panels:
        assert ax.get_xlabel() == "x (cells)" and ax.get_ylabel() == "y (cells)"
    texts = legend_texts(panels[0])
    assert {"start", "goal", "fusion (flown)", "improved A*"} <= set(texts)


def uav_at(result: fusion.FusionResult, iteration: int) -> np.ndarray:
    """The UAV's position at the end of ``iteration``: the last path point reached by then."""
    t = iteration * result.config.step / result.config.speed
    return result.path[np.flatnonzero(result.times <= t + 1e-9)[-1]]


def closest_approaches(result: fusion.FusionResult) -> list[int]:
    """Per obstacle, the iteration at which the UAV is closest to its surface."""
    out = []
    for k, obstacle in enumerate(result.obstacles):
        gaps = [
            np.linalg.norm(uav_at(result, i) - result.obstacle_positions[i, k]) - obstacle.radius
            for i in range(result.iterations + 1)
        ]
        out.append(int(np.argmin(gaps)))
    return out


@pytest.mark.parametrize("frames", [8, 20, 60])
def test_animation_frames_include_every_encounter(flights, frames: int) -> None:
    _, results = flights
    for result in results:
        assert result.found and len(result.obstacles) == 3
        chosen = method2.animation_frames(result, frames)
        assert np.all(np.diff(chosen) > 0)
        assert chosen[0] == 0 and chosen[-1] == result.iterations
        assert len(chosen) <= frames
        assert set(closest_approaches(result)) <= set(chosen.tolist()), result.seed


def test_animation_frames_are_dense_near_obstacles(flights) -> None:
    _, results = flights
    for result in results:
        chosen = method2.animation_frames(result, 40)
        near = np.array(
            [
                any(
                    np.linalg.norm(uav_at(result, i) - result.obstacle_positions[i, k]) - o.radius
                    <= result.config.safety_threshold
                    for k, o in enumerate(result.obstacles)
                )
                for i in range(result.iterations + 1)
            ]
        )
        assert 0 < near.sum() < len(near)
        # Share of frames near an obstacle against the share of iterations there.
        assert near[chosen].mean() > near.mean(), result.seed


def test_animation_frames_without_obstacles_are_evenly_spaced() -> None:
    grid, start, goal = paper_2d(20, "simple")
    result = fusion.run_fusion(grid, start, goal)
    chosen = method2.animation_frames(result, 11)
    assert len(chosen) == 11 and chosen[0] == 0 and chosen[-1] == result.iterations
    gaps = np.diff(chosen)
    assert gaps.max() - gaps.min() <= 1
    np.testing.assert_array_equal(method2.animation_frames(result, 10_000), np.arange(result.iterations + 1))


def test_animation_frames_rejects_a_budget_below_two(flights) -> None:
    with pytest.raises(ValueError, match="frames: expected an integer >= 2"):
        method2.animation_frames(flights[1][0], 1)


def test_animation_html_has_one_frame_per_selected_iteration(flights) -> None:
    grid, results = flights
    html = method2.animation_html(grid, results[0], frames=9, size=2.0, dpi=30)
    assert f"new Array({len(method2.animation_frames(results[0], 9))})" in html


def test_animation_of_a_flight_without_a_path_is_refused() -> None:
    grid = np.zeros((6, 5), dtype=bool)
    grid[3, :] = True
    result = fusion.run_fusion(grid, (0, 0), (5, 4))
    assert result.status == "no_path"
    with pytest.raises(ValueError, match="result: nothing to animate"):
        method2.animation(grid, result)


def test_the_profile_figure_draws_the_trajectory_against_its_limits() -> None:
    from uavplan.flight import Vehicle, time_parametrize
    from uavplan.plot import flight as flight_plot
    from uavplan.postprocess import fillet

    quad = Vehicle(max_speed=6.0, max_accel=2.0, max_climb_rate=1.0, max_descent_rate=0.8, max_lateral_accel=3.0)
    tr = time_parametrize(fillet(np.zeros((40, 40)), [[2, 2], [30, 2], [30, 30]], max_curvature=0.2), quad, cell_size=2.0)
    fig = flight_plot.profile_figure(tr)
    speed_ax, accel_ax = fig.axes
    lines = {line.get_label(): line for line in accel_ax.get_lines()}
    lateral = lines["lateral"].get_ydata()
    np.testing.assert_allclose(lines["magnitude"].get_ydata(), np.linalg.norm(tr.acceleration, axis=1))
    assert lines["max_lateral_accel"].get_ydata()[0] == 3.0 and lines["max_accel"].get_ydata()[0] == 2.0
    # The arc of 10 m (5 cells) is flown at the lateral limit: sqrt(3 * 10) m/s < max_speed.
    assert lateral.max() == pytest.approx(3.0, rel=1e-6) and (lateral <= 3.0 * (1 + 1e-9)).all()
    assert {"speed", "max_speed"} <= {line.get_label() for line in speed_ax.get_lines()}
    plt.close(fig)
