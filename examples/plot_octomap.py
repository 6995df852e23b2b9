"""
An OctoMap
==========

An OctoMap of a building floor (OctoMap's ``geb079.bt``, shipped as ``uavplan.data.path("geb079.bt")``, read through the OctoMap
library at its own 8 cm resolution; unknown space is blocked), and method 3 (adaptive-weight A*, Bezier smoothing) across it for a
UAV of radius 0.12 m. The figure shows the floor from above (the share of blocked voxels per
column) with the flight, and its speed profile.
"""

import matplotlib.pyplot as plt
from uavplan import data
from uavplan.experiments import mission
from uavplan.maps import load_octomap
from uavplan.plot import flight as flight_plot

octomap = data.path("geb079.bt")
floor = load_octomap(octomap)
print(f"grid {floor.grid.shape} voxels of {floor.frame.resolution} m, "
      f"{floor.grid.mean():.0%} blocked or unknown, lower corner at {floor.frame.origin} m")

flight = mission.octomap_flight(octomap, (-6.16, -0.72, 2.16), (30.48, -1.36, 1.2), radius=0.12)
print(f"{flight.result.status}: {flight.trajectory.length:.1f} m in {flight.trajectory.duration:.1f} s, "
      f"clearance {flight.result.min_clearance * floor.frame.resolution:.2f} m")
flight_plot.flight_figure(flight, title="geb079: method 3, radius 0.12 m")
plt.show()

# %%
# ``resolution=`` reads the tree coarser: a voxel is blocked when any leaf inside it is.
for resolution in (0.16, 0.32):
    coarse = load_octomap(octomap, resolution=resolution)
    print(f"{resolution} m: grid {coarse.grid.shape}, {coarse.grid.mean():.0%} blocked or unknown")
