"""
Jump-point search against A*: expansions
========================================

:func:`uavplan.shortest_path` finds the same optimal cost as :func:`uavplan.astar` by
jump-point search (Harabor & Grastien), expanding only the jump points where the path may turn.
Left: both paths on a MovingAI map, with the jump points; right: the nodes each search expanded
on seeded random block maps of growing size (:func:`uavplan.maps.random_2d`, whose goal is
always reachable).
"""

import matplotlib.pyplot as plt
import uavplan
from uavplan import data, maps
from uavplan.plot import plot_path

grid = maps.load_movingai(data.path("room-64-64-8.map"))
start, goal = (2, 2), (61, 60)
a = uavplan.astar(grid, start, goal)
j = uavplan.shortest_path(grid, start, goal)
print(f"A*: cost {a.cost:.4f}, {a.expanded} expansions; "
      f"JPS: cost {j.cost:.4f}, {j.expanded} jump points expanded, {len(j.jump_points)} on the path")

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 5))
plot_path(grid, a, ax=left, label="A*", y_axis="down", title="room-64-64-8")
left.plot(*j.path.T, "--", color="tab:blue", lw=1.2, label="JPS")
left.plot(*j.jump_points.T, "o", color="tab:blue", ms=4, label="jump points")
left.legend(fontsize=7)

sizes = [64, 128, 256, 512]
expanded = {"A*": [], "JPS": []}
for n in sizes:
    g, s, t = maps.random_2d(n, 0.2, seed=0)
    occupancy = uavplan.OccupancyGrid(g)
    expanded["A*"].append(uavplan.astar(occupancy, s, t).expanded)
    expanded["JPS"].append(uavplan.shortest_path(occupancy, s, t).expanded)
for name, counts in expanded.items():
    right.plot(sizes, counts, "o-", label=name)
right.set_xscale("log", base=2)
right.set_yscale("log")
right.set_xlabel("map side (cells), 20 % blocks")
right.set_ylabel("nodes expanded, corner to corner")
right.legend()
plt.show()
