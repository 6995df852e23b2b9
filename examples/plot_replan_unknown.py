"""
Flying into the unknown: incremental replanning with D* Lite
============================================================

The UAV knows nothing of the map at the start (every cell is assumed free). A sensor of range 8
cells reveals the true cells around it; it moves one cell per step along its plan and, whenever
a reveal changes its map, :class:`uavplan.Replanner` repairs its D* Lite search instead of
planning from scratch. :func:`uavplan.experiments.unknown.fly` flies the loop; the figure shows
the track over the obstacles it revealed (dark) and those it never saw (light), and the work of
each replan against A* from scratch.
"""
import matplotlib.pyplot as plt
import numpy as np
from uavplan import data
from uavplan.experiments.unknown import fly
from uavplan.maps import load_movingai
from uavplan.plot.unknown import plot_flight

truth = load_movingai(data.path("room-64-64-8.map"))
start, goal = (2, 2), (61, 61)
dstar = fly(truth, start, goal, sensor_range=8, planner="dstar_lite")
again = fly(truth, start, goal, sensor_range=8, planner="astar")

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 5))
plot_flight(left, truth, dstar, title=f"D* Lite: {dstar['steps']} steps, {dstar['replans']} plans")
right.semilogy(dstar["expanded"][1:], label="D* Lite (repair)")
right.semilogy(again["expanded"][1:], label="A* (from scratch)")
right.set_xlabel("replan")
right.set_ylabel("cells expanded")
right.legend()
fig.tight_layout()
print(f"expanded per replan: D* Lite {np.mean(dstar['expanded'][1:]):.0f}, A* {np.mean(again['expanded'][1:]):.0f}")
