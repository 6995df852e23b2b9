"""
A nav2 costmap: inflation as a cost
===================================

nav2's inflation layer keeps a robot off walls with a cost that decays away from them:
lethal within the robot's inscribed radius, ``252 exp(-cost_scaling_factor (d - r))``
outside. :func:`uavplan.costs.inflation` is that layer on uavplan's exact distance to the
blocked squares; added to a base cost of 1 (plain distance) it makes a
:class:`uavplan.CostGrid` whose optimal path on nav2's depot map keeps farther from the racks
than the shortest path does (shaded: the inflation cost).
"""

import matplotlib.pyplot as plt
import numpy as np
import uavplan
from uavplan import costs, data, maps
from uavplan.plot.baselines import plot_overlay

depot = maps.load_ros_map(data.path("depot.yaml"), as_costs=True)
start, goal = (30, 30), (560, 270)

# nav2's defaults on a 5 cm map: inscribed radius 0.1 m (2 cells), cost_scaling_factor 10 / m
# (0.5 per cell), inflation_radius 1.0 m (20 cells); weight 3: a cell at the robot's radius
# costs four times a free one.
layer = costs.inflation(depot.grid, 0.1 / 0.05, decay=10 * 0.05, weight=3.0, cutoff=1.0 / 0.05)
inflated = uavplan.CostGrid(1.0 + layer, model="mean")
runs = {
    "shortest": uavplan.shortest_path(depot.grid, start, goal),
    "inflation cost": uavplan.shortest_path(inflated, start, goal),
}

fig, ax = plt.subplots(figsize=(9, 5))
plot_overlay(ax, depot.grid, runs, title="depot: shortest path and the inflation-cost path")
ax.imshow(np.where(np.isinf(layer) | (layer == 0), np.nan, layer).T, origin="lower", cmap="magma_r", alpha=0.5)
ax.legend(loc="upper right", fontsize=8)
plt.show()

# %%
# Both keep off the walls' squares; the costed path pays some length for its distance from them.
for name, r in runs.items():
    clearance = uavplan.clearance(depot.grid, r.path.astype(float))
    print(f"{name:15s} length {r.length:7.1f} cells, clearance {clearance:.2f} cells")
