"""Method 2: potential fields, polyline optimisation, the fusion simulator and its tables."""

from __future__ import annotations

import math

import numpy as np
import pytest
import uavplan
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from uavplan.methods import fusion
from uavplan.experiments import method2 as fusion_experiments
from uavplan.experiments.table import Size
from uavplan.methods.fusion import FusionConfig, MovingObstacle
from uavplan.maps.blocks import paper_2d

IMPROVED = FusionConfig()
TRADITIONAL = FusionConfig(field="traditional")
LITERAL = FusionConfig(repulsion_width=1.0)


# --- independent geometry -----------------------------------------------------------------


def square_distance(a: np.ndarray, b: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Exact distance from segment a-b to each unit square centred on ``cells`` (K, 2), by
    dense sampling of the segment plus the squares' corners against the segment (an upper bound
    within 1e-3 of the truth, independent of the core)."""
    t = np.linspace(0.0, 1.0, 2001)[:, None]
    pts = a + (b - a) * t
    lo, hi = cells - 0.5, cells + 0.5
    gap = np.maximum(np.maximum(lo[None] - pts[:, None], pts[:, None] - hi[None]), 0.0)
    return np.linalg.norm(gap, axis=2).min(axis=0)


def min_clearance(grid: np.ndarray, path: np.ndarray, cap: float) -> float:
    cells = np.argwhere(grid)
    if len(cells) == 0:
        return cap
    return min(cap, min(float(square_distance(p, q, cells).min()) for p, q in zip(path[:-1], path[1:])))


# --- potential fields ---------------------------------------------------------------------


@pytest.mark.parametrize("config", [IMPROVED, TRADITIONAL, LITERAL], ids=["improved", "traditional", "literal"])
@settings(max_examples=60, deadline=None)
@given(x=st.floats(0.0, 13.0), y=st.floats(0.0, 13.0))
def test_forces_are_negative_gradients(config: FusionConfig, x: float, y: float) -> None:
    grid = np.zeros((14, 14), dtype=bool)
    grid[4, 9] = True  # one blocked square: its distance field is smooth outside it
    obstacles = [(9.0, 4.0, 0.7), (3.0, 3.0, 0.5)]
    q = np.array([x, y])
    if np.all(np.abs(q - (4, 9)) <= 0.6) or any(np.hypot(*(q - o[:2])) < o[2] + 0.1 for o in obstacles):
        return
    target = np.array([7.0, 7.5])
    if np.linalg.norm(q - target) < 1e-3:
        return
    sample = fusion.apf_field(grid, q, target, obstacles, config)
    h = 1e-6
    for axis in range(2):
        dq = np.zeros(2)
        dq[axis] = h
        up = fusion.apf_field(grid, q + dq, target, obstacles, config).potential
        down = fusion.apf_field(grid, q - dq, target, obstacles, config).potential
        numeric = -(up - down) / (2 * h)
        assert numeric == pytest.approx(sample.force[axis], rel=1e-5, abs=1e-5)
    assert np.allclose(sample.force, sample.attraction + sample.repulsion)


@settings(max_examples=100, deadline=None)
@given(
    q=st.tuples(st.floats(-20, 20), st.floats(-20, 20)),
    angle=st.floats(0, 2 * math.pi),
    fraction=st.floats(0.01, 0.999),
)
def test_improved_attraction_points_toward_the_target_within_its_reach(q, angle, fraction) -> None:
    grid = np.zeros((2, 2), dtype=bool)
    reach = 1.0 / IMPROVED.decay
    direction = np.array([math.cos(angle), math.sin(angle)])
    target = np.asarray(q) + direction * fraction * reach
    force = fusion.apf_field(grid, q, target, config=IMPROVED).attraction
    assert float(force @ direction) > 0.0
    assert abs(float(force[0] * direction[1] - force[1] * direction[0])) < 1e-9 * max(1.0, np.linalg.norm(force))
    beyond = np.asarray(q) + direction * 1.5 * reach
    assert float(fusion.apf_field(grid, q, beyond, config=IMPROVED).attraction @ direction) < 0.0


def test_the_look_ahead_is_kept_within_the_attraction_reach() -> None:
    assert IMPROVED.look_ahead < 1.0 / IMPROVED.decay
    with pytest.raises(ValueError, match="^look_ahead: must be below 1/decay"):
        FusionConfig(look_ahead=4.0)
    # The traditional attraction pulls at any distance, so there the look-ahead is free.
    FusionConfig(field="traditional", look_ahead=10.0)


# --- polyline optimisation ----------------------------------------------------------------


@st.composite
def maps_with_paths(draw):
    n = draw(st.integers(5, 18))
    density = draw(st.floats(0.0, 0.4))
    seed = draw(st.integers(0, 2**31))
    rng = np.random.default_rng(seed)
    grid = rng.random((n, n)) < density
    grid[0, 0] = grid[n - 1, n - 1] = False
    result = uavplan.astar(grid, (0, 0), (n - 1, n - 1))
    return grid, result


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    case=maps_with_paths(),
    d=st.floats(0.0, 8.0),
    r=st.floats(0.1, 1.0),
    c=st.floats(0.0, 2.0),
)
def test_polyline_guarantees(case, d: float, r: float, c: float) -> None:
    grid, result = case
    if not result.found:
        return
    path = result.path.astype(float)
    stages = fusion.polyline_stages(grid, path, safety_distance=d, sample_interval=r, clearance=c)
    input_length = uavplan.metrics.path_length(path)
    input_clear = float(fusion.segment_clearances(grid, path, c).min())
    for out in stages:
        assert np.array_equal(out[0], path[0]) and np.array_equal(out[-1], path[-1])
        for p, q in zip(out[:-1], out[1:]):
            assert uavplan.line_of_sight(grid, p, q), f"segment {p} -> {q} touches a blocked cell"
        assert uavplan.metrics.path_length(out) <= input_length + 1e-9
        assert float(fusion.segment_clearances(grid, out, c).min()) >= input_clear - 1e-9
    # The core's clearance against an independent computation, on the final path.
    if len(stages[2]) > 1:
        assert float(fusion.segment_clearances(grid, stages[2], c).min()) == pytest.approx(
            min_clearance(grid, stages[2], c), abs=2e-3
        )


def test_polyline_raises_clearance_where_the_map_allows() -> None:
    # A wall the A* path hugs, with room on the other side and slack from a bump to spend.
    grid = np.zeros((12, 12), dtype=bool)
    grid[2:10, 3] = True
    grid[6, 4] = True
    path = uavplan.astar(grid, (0, 4), (11, 4)).path.astype(float)
    before = float(fusion.segment_clearances(grid, path, 1.0).min())
    after = float(fusion.segment_clearances(grid, fusion.polyline_optimise(grid, path), 1.0).min())
    assert before < 1.0 and after > before


def test_polyline_rejects_a_colliding_input() -> None:
    grid = np.zeros((5, 5), dtype=bool)
    grid[2, 2] = True
    with pytest.raises(ValueError, match="^path: segment 0"):
        fusion.polyline_optimise(grid, [[0.0, 2.0], [4.0, 2.0]])
    with pytest.raises(ValueError, match="^sample_interval"):
        fusion.polyline_optimise(grid, [[0.0, 0.0], [1.0, 0.0]], sample_interval=0.0)
    with pytest.raises(ValueError, match="^path"):
        fusion.polyline_optimise(grid, np.zeros((3, 3)))


# --- the simulator ------------------------------------------------------------------------


def check_flight(grid: np.ndarray, result: fusion.FusionResult) -> None:
    """Independent collision check of a flight: every trajectory segment passes line_of_sight
    (with a UAV radius: the trajectory's exact clearance is >= it), and no obstacle's surface
    comes closer than the margin to the UAV's (obstacles linear between iteration ends)."""
    dt = result.config.step / result.config.speed
    traj, times = result.path, result.times
    assert np.all(np.diff(times) >= -1e-12)
    for p, q in zip(traj[:-1], traj[1:]):
        if not np.array_equal(p, q):
            assert uavplan.line_of_sight(grid, p, q)
    if result.config.radius > 0:
        assert uavplan.clearance(grid, traj) >= result.config.radius - 1e-9
    positions = result.obstacle_positions

    def centre(t: float, k: int) -> np.ndarray:
        i = min(int(t / dt + 1e-9), len(positions) - 2)
        f = t / dt - i
        return positions[i, k] + (positions[i + 1, k] - positions[i, k]) * f

    for k, obstacle in enumerate(result.obstacles):
        for t0, t1, p, q in zip(times[:-1], times[1:], traj[:-1], traj[1:]):
            a, b = p - centre(t0, k), q - centre(t1, k)
            d = b - a
            s = 0.0 if d @ d == 0 else float(np.clip(-(a @ d) / (d @ d), 0.0, 1.0))
            reach = obstacle.radius + result.config.radius + result.config.obstacle_margin
            assert np.linalg.norm(a + s * d) >= reach - 1e-6


@pytest.mark.parametrize("config", [IMPROVED, TRADITIONAL, LITERAL], ids=["improved", "traditional", "literal"])
@pytest.mark.parametrize("size,kind", [(20, "simple"), (20, "complex"), (30, "complex"), (40, "complex")])
def test_no_collision_on_seeded_scenarios(size: int, kind: str, config: FusionConfig) -> None:
    grid, start, goal = paper_2d(size, kind)
    scenarios, seeds = fusion.random_scenarios(grid, start, goal, 12, max(2, size // 10), 11, config=config)
    results = fusion.run_fusion_many(grid, start, goal, scenarios, config=config, seeds=seeds)
    assert len(results) == 12
    for r in results:
        assert r.collisions == 0, f"seed {r.seed}"
        assert r.iterations <= r.max_iterations
        assert r.found, f"seed {r.seed}: {r.status}"
        assert r.min_clearance_moving >= config.obstacle_margin - 1e-9
        assert r.min_clearance_cells > 0
        assert np.array_equal(r.path[-1], goal)
        check_flight(grid, r)


# --- the UAV's radius ---------------------------------------------------------------------

RADII = (0.5, 1.0, 1.5)

# Flights whose UAV of the given radius was cornered by a moving obstacle (seeded scenarios, seed
# as in check_radius_flights). Not hidden: the static guarantee holds in them too, but a wide UAV
# has less room to dodge (a bouncing obstacle flies over blocks into a stretch where the UAV's
# clearance-r free space is a corridor). (case, radius) -> scenario seeds with collisions; any
# change to this list is a change in behaviour to look at.
CORNERED = {
    ("paper 20 simple", 1.5): {961975133},
    ("random 1", 1.5): {4010755824},
}


def clear_cell(grid: np.ndarray, corner: tuple[int, int], radius: float) -> tuple[int, int]:
    """The free cell nearest to ``corner`` whose centre has clearance >= radius."""
    cells = sorted(np.argwhere(~grid.astype(bool)).tolist(), key=lambda c: (abs(c[0] - corner[0]) + abs(c[1] - corner[1]), c))
    return next((x, y) for x, y in cells if uavplan.clearance(grid, [[float(x), float(y)]]) >= radius)


def check_radius_flights(grid: np.ndarray, corners, config: FusionConfig, scenarios: int, seed: int) -> tuple[int, int, set[int]]:
    """Flies ``scenarios`` seeded moving-obstacle scenarios and the static flight between the
    cells with clearance >= radius nearest to ``corners``; asserts the radius on every polyline
    stage and on every flown path. Returns (flights, reached, seeds of the flights that
    collided with a moving obstacle)."""
    radius = config.radius
    start, goal = (clear_cell(grid, c, radius) for c in corners)
    plan = fusion.global_plan(grid, start, goal, config)
    if not plan.found:
        return 0, 0, set()
    for stage in (plan.first, plan.second, plan.path):
        assert uavplan.clearance(grid, stage) >= radius - 1e-9
    static = fusion.run_fusion(grid, start, goal, config=config)
    assert static.found and static.collisions == 0
    scen, seeds = fusion.random_scenarios(grid, start, goal, scenarios, max(2, grid.shape[0] // 10), seed, config=config)
    results = [static, *fusion.run_fusion_many(grid, start, goal, scen, config=config, seeds=seeds)]
    collided = set()
    for r in results:
        assert r.status in ("found", "budget_exhausted")
        flown = uavplan.clearance(grid, r.path)
        assert flown >= radius - 1e-9, f"seed {r.seed}: {flown} < {radius}"
        assert r.min_clearance_cells == pytest.approx(flown, abs=1e-9)
        if r.collisions:
            collided.add(r.seed)
            continue
        assert r.min_clearance_moving >= config.obstacle_margin - 1e-9
        check_flight(grid, r)
    return len(results), sum(r.found for r in results), collided


@pytest.mark.parametrize("radius", RADII)
def test_the_radius_is_kept_on_the_paper_maps(radius: float) -> None:
    flights = reached = 0
    for size in (20, 30, 40, 50):
        for kind in ("simple", "complex"):
            grid, _, _ = paper_2d(size, kind)
            n, k, collided = check_radius_flights(grid, [(0, 0), (size - 1, size - 1)], FusionConfig(radius=radius), 6, 11)
            assert collided == CORNERED.get((f"paper {size} {kind}", radius), set())
            flights, reached = flights + n, reached + k
    # Radius 1 and above closes the complex maps' passages (no path there, which is a status).
    assert flights >= (48 if radius < 1 else 18) and reached * 10 >= flights * 8, f"{reached}/{flights}"


@pytest.mark.parametrize("radius", RADII)
def test_the_radius_is_kept_on_seeded_random_maps(radius: float) -> None:
    flights = reached = 0
    for seed in range(6):
        grid = np.random.default_rng(seed).random((24, 24)) < 0.04
        n, k, collided = check_radius_flights(grid, [(1, 1), (22, 22)], FusionConfig(radius=radius), 4, seed)
        assert collided == CORNERED.get((f"random {seed}", radius), set())
        flights, reached = flights + n, reached + k
    assert flights >= 25 and reached * 10 >= flights * 9, f"{reached}/{flights}"


def test_radius_zero_is_the_point_uav() -> None:
    grid, start, goal = paper_2d(20, "complex")
    a = fusion.run_fusion(grid, start, goal, 3, seed=4)
    b = fusion.run_fusion(grid, start, goal, 3, seed=4, config=FusionConfig(radius=0.0))
    assert np.array_equal(a.path, b.path) and a.collisions == b.collisions == 0
    # At radius 0 the reported clearance leaves the border out, as before the radius existed.
    cells = fusion.segment_clearances(grid, a.path, math.inf).min()
    assert a.min_clearance_cells == pytest.approx(cells, abs=1e-12)
    assert a.min_clearance_cells >= uavplan.clearance(grid, a.path)


@pytest.mark.parametrize("value", [-0.5, math.nan, math.inf])
def test_a_bad_radius_names_it(value: float) -> None:
    with pytest.raises(ValueError, match="^radius: must be a finite number >= 0"):
        FusionConfig(radius=value)
    with pytest.raises(TypeError, match="^radius"):
        FusionConfig(radius="1")  # type: ignore[arg-type]


def test_start_or_goal_closer_than_the_radius_is_an_error() -> None:
    grid, start, goal = paper_2d(20, "simple")
    config = FusionConfig(radius=1.0)
    with pytest.raises(ValueError, match=r"^start: cell \(0, 0\) is closer than radius 1"):
        fusion.run_fusion(grid, start, goal, config=config)
    inner = clear_cell(grid, (0, 0), 1.0)
    with pytest.raises(ValueError, match=r"^goal: cell \(19, 19\) is closer than radius 1"):
        fusion.global_plan(grid, inner, goal, config)
    with pytest.raises(ValueError, match="^start"):
        fusion.random_scenarios(grid, start, goal, 2, 2, 0, config=config)


def test_terminates_within_the_iteration_limit() -> None:
    grid, start, goal = paper_2d(30, "complex")
    short = fusion.run_fusion(grid, start, goal, 3, seed=1, config=FusionConfig(max_iterations=50))
    assert short.status == "budget_exhausted" and short.iterations == short.max_iterations == 50
    assert short.obstacle_positions.shape == (51, 3, 2)
    assert 0 < short.remaining_distance < short.plan.length
    walled = np.zeros((10, 10), dtype=bool)
    walled[5, :] = True
    none = fusion.run_fusion(walled, (0, 0), (9, 9))
    assert none.status == "no_path" and none.iterations == 0 and len(none.path) == 0
    assert none.max_iterations == 0 and math.isnan(none.remaining_distance)
    assert fusion.run_fusion(walled, (0, 0), (9, 9), config=FusionConfig(max_iterations=7)).max_iterations == 7
    here = fusion.run_fusion(walled, (0, 0), (0, 0))
    assert here.found and here.iterations == 0 and here.remaining_distance == 0.0


# --- the iteration budget -------------------------------------------------------------------


def block_map(size: int, blocks: int, seed: int) -> np.ndarray:
    """An open ``size`` x ``size`` map with ``blocks`` seeded rectangles (sides size/40 to
    size/10), none covering the corners (0, 0) and (size-1, size-1)."""
    rng = np.random.default_rng(seed)
    grid = np.zeros((size, size), dtype=bool)
    for _ in range(blocks):
        w, h = rng.integers(size // 40, size // 10 + 1, size=2)
        x, y = rng.integers(0, size - w), rng.integers(0, size - h)
        grid[x : x + w, y : y + h] = True
    grid[:3, :3] = grid[-3:, -3:] = False
    return grid


@pytest.mark.parametrize("size,blocks", [(200, 0), (200, 8), (400, 0), (400, 16)])
def test_the_default_budget_reaches_the_goal_on_large_maps(size: int, blocks: int) -> None:
    grid = block_map(size, blocks, seed=size + blocks)
    start, goal = (0, 0), (size - 1, size - 1)
    static = fusion.run_fusion(grid, start, goal)
    assert static.found and static.collisions == 0 and static.remaining_distance == 0.0
    # More than the paper's 1000 steps are needed, and the automatic budget gives them.
    assert static.iterations > 1000
    assert static.max_iterations == max(1000, math.ceil(5 * static.plan.length / 0.2))
    scenarios, seeds = fusion.random_scenarios(grid, start, goal, 3, 3, seed=size)
    for r in fusion.run_fusion_many(grid, start, goal, scenarios, seeds=seeds):
        assert r.found, f"seed {r.seed}: {r.status}, {r.remaining_distance:.1f} cells left"
        assert r.collisions == 0 and r.apf_activations > 0
        assert r.max_iterations == static.max_iterations and r.iterations < r.max_iterations


def test_the_automatic_budget_is_the_documented_formula() -> None:
    # Open 200 x 200, corner to corner: the optimised path is the straight diagonal,
    # L = 199 sqrt 2 = 281.428 cells, so max(1000, ceil(5 L / 0.2)) = ceil(7035.71) = 7036.
    grid = np.zeros((200, 200), dtype=bool)
    r = fusion.run_fusion(grid, (0, 0), (199, 199))
    assert r.plan.length == pytest.approx(199 * math.sqrt(2), rel=1e-12)
    assert r.max_iterations == 7036
    # The same at l = 0.5: ceil(5 * 281.428 / 0.5) = ceil(2814.28) = 2815.
    assert fusion.run_fusion(grid, (0, 0), (199, 199), config=FusionConfig(step=0.5)).max_iterations == 2815
    # A 40-cell route needs 5 * 40 / 0.2 = 1000 exactly; shorter ones keep the floor of 1000.
    assert fusion.run_fusion(grid, (0, 0), (40, 0)).max_iterations == 1000
    assert fusion.run_fusion(grid, (0, 0), (10, 0)).max_iterations == 1000
    assert fusion.run_fusion(grid, (0, 0), (41, 0)).max_iterations == 1025


def test_an_explicit_budget_wins() -> None:
    grid = np.zeros((200, 200), dtype=bool)
    r = fusion.run_fusion(grid, (0, 0), (199, 199), config=FusionConfig(max_iterations=50))
    assert (r.status, r.iterations, r.max_iterations) == ("budget_exhausted", 50, 50)
    # 50 steps of 0.2 along the straight diagonal: 10 cells flown, the rest remains.
    assert r.remaining_distance == pytest.approx(199 * math.sqrt(2) - 10.0, abs=1e-9)
    assert math.isnan(r.length) and np.allclose(r.path[-1], 10.0 / math.sqrt(2))
    # The paper's 1000 stop a flight that needs 1408 steps, 200 cells along.
    paper = fusion.run_fusion(grid, (0, 0), (199, 199), config=fusion_experiments.PAPER_CONFIG)
    assert (paper.status, paper.iterations, paper.max_iterations) == ("budget_exhausted", 1000, 1000)
    assert paper.remaining_distance == pytest.approx(199 * math.sqrt(2) - 200.0, abs=1e-6)
    assert fusion.run_fusion(grid, (0, 0), (199, 199), config=FusionConfig(max_iterations=10_000)).max_iterations == 10_000


def test_static_flight_follows_the_optimised_path() -> None:
    grid, start, goal = paper_2d(40, "simple")
    r = fusion.run_fusion(grid, start, goal)
    assert r.found and r.apf_activations == 0 and r.collisions == 0
    assert r.length == pytest.approx(r.plan.length, rel=1e-12)
    assert r.iterations == math.ceil(r.plan.length / 0.2 - 1e-9)
    assert r.time_to_goal == pytest.approx(r.iterations * 0.2)
    assert r.plan.expanded > 0 and r.plan.grid_path.dtype == np.int64


def test_same_seed_same_trajectory() -> None:
    grid, start, goal = paper_2d(20, "complex")
    a = fusion.run_fusion(grid, start, goal, 3, seed=5)
    b = fusion.run_fusion(grid, start, goal, 3, seed=5)
    c = fusion.run_fusion(grid, start, goal, 3, seed=6)
    assert a.seed == 5 and a.obstacles == b.obstacles
    assert np.array_equal(a.path, b.path) and np.array_equal(a.times, b.times)
    assert a.obstacles != c.obstacles


def test_head_on_obstacle_switches_on_the_field() -> None:
    grid = np.zeros((20, 9), dtype=bool)
    obstacle = MovingObstacle.bounce((15.0, 4.0), (-0.4, 0.0), 0.8)
    for config in (IMPROVED, TRADITIONAL):
        r = fusion.run_fusion(grid, (0, 4), (19, 4), [obstacle], config=config)
        assert r.found and r.apf_activations >= 1 and r.apf_iterations > 0 and r.collisions == 0
        check_flight(grid, r)


def test_bouncing_obstacles_stay_inside_the_map() -> None:
    grid = np.zeros((8, 6), dtype=bool)
    obstacle = MovingObstacle.bounce((2.0, 2.0), (1.7, -0.9), 0.6)
    loop = MovingObstacle.loop([(6.0, 1.0), (6.0, 4.0)], 0.5, 0.4)
    r = fusion.run_fusion(grid, (0, 5), (7, 0), [obstacle, loop], config=FusionConfig(max_iterations=300))
    pos = r.obstacle_positions[:, 0]
    assert pos[:, 0].min() >= -0.5 + 0.6 - 1e-9 and pos[:, 0].max() <= 7.5 - 0.6 + 1e-9
    assert pos[:, 1].min() >= -0.5 + 0.6 - 1e-9 and pos[:, 1].max() <= 5.5 - 0.6 + 1e-9
    assert np.allclose(r.obstacle_positions[0, 1], (6.0, 1.0))
    with pytest.raises(ValueError, match=r"obstacles\[0\]\.position"):
        fusion.run_fusion(grid, (0, 5), (7, 0), [MovingObstacle.bounce((0.0, 0.0), (1.0, 0.0), 0.6)])


def test_releases_the_interpreter() -> None:
    from concurrent.futures import ThreadPoolExecutor

    grid, start, goal = paper_2d(30, "complex")
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda s: fusion.run_fusion(grid, start, goal, 3, seed=s), range(8)))
    again = [fusion.run_fusion(grid, start, goal, 3, seed=s) for s in range(8)]
    assert all(np.array_equal(a.path, b.path) for a, b in zip(results, again))


# --- configuration ------------------------------------------------------------------------


@pytest.mark.parametrize(
    "name,value",
    [
        ("step", 0.0),
        ("step", -0.2),
        ("step", math.nan),
        ("max_iterations", 0),
        ("max_iterations", -1),
        ("max_iterations", -5),
        ("max_iterations", 10_000_001),
        ("attractive_gain", -30.0),
        ("repulsive_gain", math.nan),
        ("influence_distance", 0.0),
        ("smoothing", math.inf),
        ("decay", 0.0),
        ("safety_threshold", -1.0),
        ("obstacle_margin", -0.1),
        ("speed", 0.0),
        ("stall_window", 1),
        ("prediction_horizon", -1.0),
        ("repulsion_width", 0.0),
        ("polyline_safety_distance", -1.0),
        ("polyline_sample_interval", 0.0),
        ("polyline_clearance", math.nan),
        ("field", "magnetic"),
        ("heuristic", "psychic"),
    ],
)
def test_bad_config_values_name_the_parameter(name: str, value: object) -> None:
    with pytest.raises(ValueError, match=f"^{name}"):
        FusionConfig(**{name: value})


@pytest.mark.parametrize("name,value", [("max_iterations", 10.5), ("max_iterations", 2.5), ("max_iterations", True), ("max_iterations", "1000"), ("step", "0.2"), ("field", 3)])
def test_wrong_config_types_name_the_parameter(name: str, value: object) -> None:
    with pytest.raises(TypeError, match=f"^{name}"):
        FusionConfig(**{name: value})


def test_config_defaults_are_table_5() -> None:
    c = FusionConfig()
    assert (c.attractive_gain, c.repulsive_gain, c.influence_distance, c.step, c.smoothing) == (30.0, 10.0, 4.0, 0.2, 0.7)
    # The iteration limit is automatic by default; the reproduction sets Table 5's 1000.
    assert c.max_iterations is None and FusionConfig(max_iterations=None) == c
    assert fusion_experiments.PAPER_CONFIG == c.replace(max_iterations=1000)
    assert c.replace(step=0.1).step == 0.1
    with pytest.raises(TypeError, match="^config"):
        fusion.run_fusion(np.zeros((4, 4)), (0, 0), (3, 3), config={"step": 0.2})


def test_bad_obstacles_and_grids() -> None:
    with pytest.raises(ValueError, match="^radius"):
        MovingObstacle.bounce((1.0, 1.0), (0.0, 0.0), 0.0)
    with pytest.raises(ValueError, match="^waypoints"):
        MovingObstacle.loop([], 0.3, 0.5)
    with pytest.raises(ValueError, match="^speed"):
        MovingObstacle.loop([(1.0, 1.0)], -1.0, 0.5)
    with pytest.raises(TypeError, match=r"^scenarios\[0\]\[0\]"):
        fusion.run_fusion_many(np.zeros((4, 4)), (0, 0), (3, 3), [["not an obstacle"]])
    with pytest.raises(ValueError, match="^grid"):
        fusion.run_fusion(np.zeros((4, 4, 4)), (0, 0, 0), (3, 3, 3))
    with pytest.raises(ValueError, match="^start"):
        fusion.run_fusion(np.ones((4, 4), dtype=np.uint8), (0, 0), (3, 3))
    # A float array with every cell nonzero is more likely probabilities or costs than walls.
    with pytest.raises(ValueError, match="^grid: every cell .* pass threshold="):
        fusion.run_fusion(np.ones((4, 4)), (0, 0), (3, 3))
    with pytest.raises(ValueError, match="^count"):
        fusion.random_obstacles(np.zeros((4, 4)), [[0.0, 0.0], [3.0, 3.0]], -1, 0)


# --- tables -------------------------------------------------------------------------------


def test_tables_4_and_5() -> None:
    t4 = fusion_experiments.table4()
    assert len(t4.rows) == 7 and t4.column("Step") == tuple(range(1, 8))
    t5 = fusion_experiments.table5()
    used = dict(zip(t5.column("Parameter"), t5.column("Used")))
    assert used["Attractive gain k"] == 30.0 and used["Maximum iterations"] == 1000
    assert used["Decay factor alpha (1/cells)"] == 0.25


@pytest.mark.parametrize("table", [fusion_experiments.table6, fusion_experiments.table7])
def test_tables_6_and_7(table) -> None:
    t = table(obstacle_scenarios=2)
    assert len(t.rows) == 4 * 3
    algorithms = t.column("Algorithm")
    assert algorithms[:2] == ("Improved A* (method 1)", "Fusion")
    paper = fusion_experiments.PAPER_TABLE6 if table is fusion_experiments.table6 else fusion_experiments.PAPER_TABLE7
    assert t.column("Length (paper)")[1] == paper[0][2][0] and t.column("Iterations (paper)")[0] == paper[0][1][1]
    assert all(isinstance(v, float) and v > 0 for v in t.column("Length (ours)")[::3])


def test_claims_statistics_and_field_comparison() -> None:
    claims = fusion_experiments.claims()
    assert claims.column("Paper: best change %")[:2] == (-8.67, -60.49)
    assert set(claims.column("Verdict")) <= {"holds", "inconclusive", "does not hold"}
    stats = fusion_experiments.statistics(scenarios=2, sizes=(20,), kinds=("complex",))
    assert stats.column("Map size") == (Size(20, 20), "all") and stats.column("Collisions") == (0, 0)
    apf = fusion_experiments.apf_comparison(scenarios=2, sizes=(20,), kinds=("simple",))
    assert len(apf.rows) == len(fusion_experiments.FIELD_VARIANTS)
    assert apf.column("Collisions") == (0, 0, 0)
