"""
A ROS map to a QGroundControl mission
=====================================

A ROS ``map_server`` map (nav2's depot, shipped as ``uavplan.data.path("depot.yaml")``, 5 cm cells) planned with method 1
for a UAV of radius 0.25 m, flown within a small quadrotor's limits, placed on the Earth at
PX4's simulator home and written as a QGroundControl ``.plan``, a MAVLink waypoint file and a
GeoJSON route (:func:`uavplan.experiments.mission.ros_flight` does each step; the user guide's
"Missions out" page does them one by one).
"""
import json
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
from uavplan import data
from uavplan.experiments import mission
from uavplan.plot import flight as flight_plot

out = Path(tempfile.mkdtemp(prefix="uavplan-gallery-"))
depot = mission.ros_flight(data.path("depot.yaml"), (1.5, 1.5), (28.0, 13.5), radius=0.25, altitude=1.5, out=out)
flight_plot.flight_figure(depot, title="depot: method 1, radius 0.25 m")
plt.show()

# %%
# The mission as QGroundControl reads it: home, then one item per waypoint, then the landing.
plan = json.loads(depot.files["plan"].read_text())
for item in plan["mission"]["items"][:4]:
    print(item["command"], [round(v, 7) if isinstance(v, float) else v for v in item["params"][4:7]])
print("...", len(plan["mission"]["items"]), "items")

# %%
# The MAVLink waypoint file (``QGC WPL 110``):
print(depot.files["waypoints"].read_text())
