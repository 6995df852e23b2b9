"""
The fusion dodging two moving obstacles
=======================================

Method 2: improved A* plans the static route, the three-stage polyline optimisation straightens
it, and the improved potential field steers the UAV around two moving discs that cross it,
whose motion is known over the prediction horizon. The first figure is the whole flight with
the obstacles' trails; below it, the animation (its frames crowd around the encounters).
"""
import matplotlib.pyplot as plt
import numpy as np
from uavplan import maps
from uavplan.methods import MovingObstacle, run_fusion
from uavplan.plot import method2

grid, start, goal = maps.paper_2d(20, "complex")
discs = [
    MovingObstacle("bounce", 0.8, position=(10.0, 3.0), velocity=(0.0, 0.6)),
    MovingObstacle("loop", 0.6, waypoints=((6.0, 9.0), (9.0, 12.0), (6.0, 14.0)), speed=0.5),
]
flight = run_fusion(grid, start, goal, discs)
print(f"{flight.status} in {flight.time_to_goal:.1f} s, {flight.iterations} steps, "
      f"{flight.collisions} collisions, closest approach to a moving disc "
      f"{flight.min_clearance_moving:.2f} cells, field active for {flight.apf_iterations} steps")

fig, ax = plt.subplots(figsize=(8, 5.5), layout="constrained")  # room for the legend beside the map
method2.draw_flight(ax, grid, flight)
plt.show()

# %%
# The distance from the UAV to each disc's surface over the flight:
positions = flight.obstacle_positions  # (steps + 1, discs, 2)
uav = flight.path[: len(positions)]
fig, ax = plt.subplots(figsize=(7, 2.5))
for k, disc in enumerate(flight.obstacles):
    gap = np.linalg.norm(positions[:, k] - uav, axis=1) - disc.radius
    ax.plot(flight.times[: len(gap)], gap, label=f"obstacle {k + 1} ({disc.kind})")
ax.axhline(0.0, color="black", lw=0.8)
ax.set_xlabel("time (s)")
ax.set_ylabel("surface distance (cells)")
ax.legend(fontsize=7)
plt.show()

# %%
# The animation, as self-contained JavaScript (:func:`uavplan.plot.method2.animation_html`;
# the built gallery shows a block's last value through its ``_repr_html_``, as a notebook does).


class Html:
    def __init__(self, text):
        self.text = text

    def _repr_html_(self):
        return self.text


Html(method2.animation_html(grid, flight, frames=30, size=4.0, dpi=60))
