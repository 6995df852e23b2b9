"""uavplan.Replanner (D* Lite, issue 22): after every update, move and goal change its plan costs
what a fresh shortest_path on the current map costs and is a valid path there; no path is a
status and the update that frees the goal brings the path back; following its own plan on a
static map it never oscillates."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, precondition, rule
from pathcheck import grid_path_problem

import uavplan

CONNECTIVITIES = {2: (None, 4, 8), 3: (None, 6, 18, 26)}


def admitted(step: np.ndarray, connectivity: int | None) -> bool:
    """Whether a move by ``step`` is one of the connectivity's (by how many axes it changes)."""
    axes = int(np.count_nonzero(step))
    most = {None: len(step), 4: 1, 8: 2, 6: 1, 18: 2, 26: 3}[connectivity]
    return 1 <= axes <= most


class ReplanMachine(RuleBasedStateMachine):
    """A random map (occupancy or costs, 2D or 3D) and a random sequence of edits, moves (along
    the plan or anywhere) and goal changes; the model is the map as a NumPy array."""

    @initialize(
        ndim=st.sampled_from([2, 3]),
        seed=st.integers(0, 2**32 - 1),
        density=st.sampled_from([0.0, 0.15, 0.3]),
        choice=st.integers(0, 3),
        corner_cutting=st.booleans(),
        radius=st.sampled_from([0.0, 0.0, 0.5, 0.8, 1.2]),
        model=st.sampled_from([None, None, "mean", "enter"]),
    )
    def build(self, ndim, seed, density, choice, corner_cutting, radius, model):
        self.rng = np.random.default_rng(seed)
        shape = tuple(self.rng.integers(3, 10, size=2)) if ndim == 2 else tuple(self.rng.integers(3, 6, size=3))
        blocked = self.rng.random(shape) < density
        self.model = model
        self.costs = np.where(blocked, np.inf, self.rng.integers(1, 5, size=shape).astype(float))
        self.connectivity = CONNECTIVITIES[ndim][choice % len(CONNECTIVITIES[ndim])]
        self.corner_cutting = corner_cutting and radius == 0.0
        self.radius = radius
        ends = self.valid_cells()
        assume(len(ends) >= 2)
        picks = self.rng.choice(len(ends), size=2, replace=False)
        self.start, self.goal = (tuple(int(v) for v in ends[i]) for i in picks)
        self.rp = uavplan.Replanner(self.grid(), self.start, self.goal, **self.options())
        self.last = self.rp.plan()

    def options(self) -> dict:
        return {"connectivity": self.connectivity, "corner_cutting": self.corner_cutting, "radius": self.radius}

    def walls(self) -> np.ndarray:
        return np.isinf(self.costs)

    def grid(self):
        return uavplan.CostGrid(self.costs, model=self.model) if self.model else uavplan.OccupancyGrid(self.walls())

    def planning(self) -> np.ndarray:
        """The cells a path may not use: the blocked cells, with a radius also those whose
        centre is closer than it to a blocked square or the border (exact point clearance)."""
        if getattr(self, "_planning", None) is None:
            walls = self.walls()
            if self.radius > 0:
                near = [uavplan.clearance(walls, [c]) < self.radius for c in np.ndindex(*walls.shape)]
                walls = walls | np.array(near).reshape(walls.shape)
            self._planning = walls
        return self._planning

    def valid_cells(self) -> np.ndarray:
        return np.argwhere(~self.planning())

    def random_cell(self) -> tuple[int, ...]:
        return tuple(int(self.rng.integers(0, n)) for n in self.costs.shape)

    @rule(count=st.integers(1, 6), blocking=st.floats(0.0, 1.0))
    def update(self, count, blocking):
        cells = [self.random_cell() for _ in range(count)]
        if self.model:
            values = [np.inf if self.rng.random() < blocking else float(self.rng.integers(1, 6)) / 2 for _ in cells]
        else:
            values = [bool(self.rng.random() < blocking) for _ in cells]
        for c, v in zip(cells, values):
            self.costs[c] = v if self.model else (np.inf if v else 1.0)
        self._planning = None
        self.rp.update(cells, values)

    @precondition(lambda self: self.last.found and len(self.last.path) > 1)
    @rule()
    def follow(self):
        self.start = tuple(int(v) for v in self.last.path[1])
        self.rp.move_to(self.start)

    @precondition(lambda self: len(self.valid_cells()) > 0)
    @rule(goal=st.booleans())
    def jump(self, goal):
        """The start (``move_to``) or the goal (``set_goal``) to any valid cell."""
        ends = self.valid_cells()
        cell = tuple(int(v) for v in ends[self.rng.integers(len(ends))])
        if goal:
            self.goal = cell
            self.rp.set_goal(cell)
        else:
            self.start = cell
            self.rp.move_to(cell)

    @invariant()
    def equals_a_fresh_search(self):
        r = self.rp.plan()
        self.last = r
        assert (self.rp.start, self.rp.goal) == (self.start, self.goal)
        planning = self.planning()
        if planning[self.start] or planning[self.goal]:
            assert r.status == "no_path" and "blocked" in r.message
            with pytest.raises(ValueError):
                uavplan.shortest_path(self.grid(), self.start, self.goal, **self.options())
            return
        fresh = uavplan.shortest_path(self.grid(), self.start, self.goal, **self.options())
        assert r.status == fresh.status, (r.message, fresh.message)
        if not fresh.found:
            assert r.cost == math.inf and len(r.path) == 0
            return
        assert r.cost == pytest.approx(fresh.cost, rel=1e-9, abs=1e-9)
        problem = grid_path_problem(planning, r.path, self.start, self.goal, self.corner_cutting)
        assert problem is None, problem
        steps = np.diff(r.path, axis=0)
        assert all(admitted(s, self.connectivity) for s in steps)
        if self.radius > 0:
            assert r.min_clearance >= self.radius * (1 - 1e-12)
        assert np.array_equal(self.rp.occupancy.to_numpy(), self.walls())


TestReplanMachine = ReplanMachine.TestCase


@settings(deadline=None)
@given(
    ndim=st.sampled_from([2, 3]),
    seed=st.integers(0, 2**32 - 1),
    corner_cutting=st.booleans(),
    radius=st.sampled_from([0.0, 0.7]),
)
def test_following_its_own_plan_takes_as_many_moves_as_the_plan_has_steps(ndim, seed, corner_cutting, radius):
    rng = np.random.default_rng(seed)
    shape = (16, 12) if ndim == 2 else (7, 6, 5)
    walls = rng.random(shape) < 0.25
    grid = uavplan.OccupancyGrid(walls)
    free = [c for c in np.argwhere(~walls) if not radius or uavplan.clearance(walls, [c]) >= radius]
    assume(len(free) >= 2)
    start, goal = (tuple(int(v) for v in free[i]) for i in rng.choice(len(free), 2, replace=False))
    options = {"corner_cutting": corner_cutting and not radius, "radius": radius}
    rp = uavplan.Replanner(grid, start, goal, **options)
    first = rp.plan()
    assert first.status == uavplan.shortest_path(grid, start, goal, **options).status
    assume(first.found)
    moves = 0
    while rp.start != goal:
        r = rp.plan()
        assert len(r.path) == len(first.path) - moves and r.cost <= first.cost
        rp.move_to(r.path[1])
        moves += 1
    assert moves == len(first.path) - 1


def test_an_unreachable_goal_is_no_path_until_an_update_frees_it():
    grid = np.zeros((9, 9, 4), dtype=bool)
    rp = uavplan.Replanner(grid, (0, 4, 1), (8, 4, 2), connectivity=6)
    assert rp.plan().cost == 9.0
    wall = [(4, y, z) for y in range(9) for z in range(4)]
    rp.update(wall, True)
    shut = rp.plan()
    assert (shut.status, shut.cost, shut.path.shape) == ("no_path", math.inf, (0, 3))
    assert shut.message == "the goal (8, 4, 2) is not reachable from the start (0, 4, 1) on the current map"
    rp.update([(4, 0, 3)], False)
    back = rp.plan()
    assert back.found and back.cost == (4 + 4 + 2) + (4 + 4 + 1)  # through the gap at (4, 0, 3), Manhattan
    rp.update([(8, 4, 2)], True)
    assert rp.plan().message == "the goal (8, 4, 2) is blocked on the current map"


def test_a_cost_update_below_the_least_cost_keeps_plans_optimal():
    costs = np.full((12, 12), 4.0)
    rp = uavplan.Replanner(uavplan.CostGrid(costs, model="enter"), (0, 0), (11, 11))
    assert rp.plan().cost == pytest.approx(11 * math.sqrt(2) * 4)
    costs[:, 0] = costs[11, :] = 0.25  # a cheap road round the edge, cheaper than any cell was
    rp.update(np.argwhere(costs == 0.25), 0.25)
    want = uavplan.shortest_path(uavplan.CostGrid(costs, model="enter"), (0, 0), (11, 11)).cost
    assert rp.plan().cost == pytest.approx(want) == pytest.approx(20 * 0.25 + math.sqrt(2) * 0.25)  # cut the corner cell


def test_stats_count_the_repairs():
    rp = uavplan.Replanner(np.zeros((30, 30)), (0, 0), (29, 29))
    first = rp.plan()
    s = rp.stats
    assert (s.plans, s.last_expanded, s.total_expanded) == (1, first.expanded, first.expanded)
    rp.update([(15, y) for y in range(25)], True)
    second = rp.plan()
    s = rp.stats
    assert s.plans == 2 and s.last_expanded == second.expanded > 0
    assert s.total_expanded == first.expanded + second.expanded
    assert s.total_elapsed_s >= s.last_elapsed_s > 0


@pytest.mark.parametrize(
    ("call", "error", "start"),
    [
        (lambda rp: rp.update([(0, 40)], True), IndexError, "cells: y must be in 0..9"),
        (lambda rp: rp.update([(0, 1), (0, 2)], [True]), ValueError, "values: expected one value or 2"),
        (lambda rp: rp.update([(0, 1.5)], True), TypeError, "cells: cells must be integers"),
        (lambda rp: rp.update([(0, 1)], np.nan), ValueError, "values: NaN"),
        (lambda rp: rp.update([(0, 1, 2)], True), ValueError, "cells: expected a cell or a (k, 2)"),
        (lambda rp: rp.move_to((5, 5)), ValueError, "cell: cell [5, 5] is blocked"),
        (lambda rp: rp.set_goal((-1, 5)), IndexError, "cell: x must be in 0..9"),
    ],
)
def test_bad_input_names_the_argument(call, error, start):
    grid = np.zeros((10, 10), dtype=bool)
    grid[5, 5] = True
    rp = uavplan.Replanner(grid, (0, 0), (9, 9))
    with pytest.raises(error) as e:
        call(rp)
    assert str(e.value).startswith(start), str(e.value)
    assert rp.plan().cost == uavplan.shortest_path(grid, (0, 0), (9, 9)).cost  # nothing changed


def test_constructor_errors():
    with pytest.raises(ValueError, match="^radius: needs corner_cutting=False"):
        uavplan.Replanner(np.zeros((5, 5)), (2, 2), (3, 3), radius=1.0, corner_cutting=True)
    with pytest.raises(ValueError, match="^start: cell .* closer than radius 1.5"):
        uavplan.Replanner(np.zeros((9, 9)), (0, 0), (4, 4), radius=1.5)
    with pytest.raises(ValueError, match="^grid: the replanner needs every finite cost > 0"):
        uavplan.Replanner(uavplan.CostGrid(np.zeros((3, 3))), (0, 0), (2, 2))
    with pytest.raises(ValueError, match="^connectivity: must be 6, 18 or 26"):
        uavplan.Replanner(np.zeros((3, 3, 3)), (0, 0, 0), (2, 2, 2), connectivity=8)
    rp = uavplan.Replanner(uavplan.CostGrid(np.ones((3, 3))), (0, 0), (2, 2))
    with pytest.raises(ValueError, match="^values: a cost must be > 0"):
        rp.update([(1, 1)], 0.0)
