"""
A GeoJSON geofence into a QGroundControl plan
=============================================

A no-fly zone drawn in WGS84 (a GeoJSON polygon, as a UTM service or a planning tool exports
it) is rasterised onto nav2's depot map through the map's place on the Earth
(:func:`uavplan.costs.geofence`: every cell whose square meets the zone costs ``inf``). The
optimal path on that :class:`uavplan.CostGrid` goes round it, and
:func:`uavplan.export.write_qgc_plan` writes the zone into the plan's ``geoFence`` as an
exclusion polygon, so QGroundControl and the autopilot enforce what the planner avoided.
"""
import json
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import uavplan
from uavplan import costs, data, export, maps
from uavplan.geo import GeoFrame
from uavplan.plot.baselines import plot_overlay

depot = maps.load_ros_map(data.path("depot.yaml"))
earth = GeoFrame.on_map(depot.frame, 47.397742, 8.545594, 488.0)   # PX4's simulator home

# The zone as a GeoJSON FeatureCollection, [lon, lat] (here made from cells for the example).
corners = earth.to_geodetic([[250.3, 40.3], [340.7, 40.3], [340.7, 260.7], [250.3, 260.7]])
ring = [[lon, lat] for lat, lon, _ in corners.tolist()]
zones = {"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"name": "crane"}, "geometry": {"type": "Polygon", "coordinates": [ring + ring[:1]]}}]}

fence = costs.geofence(depot.grid.shape, earth, zones)
grid = uavplan.CostGrid(np.where(depot.grid, np.inf, 1.0 + fence))
result = uavplan.shortest_path(grid, (30, 30), (560, 270))

fig, ax = plt.subplots(figsize=(9, 5))
plot_overlay(ax, depot.grid, {"optimal": result}, title="depot: the path round a no-fly zone")
ax.imshow(np.where(np.isinf(fence), 1.0, np.nan).T, origin="lower", cmap="Reds", vmin=0, vmax=1.5, alpha=0.6)
ax.legend(loc="upper right", fontsize=8)
plt.show()

# %%
# The plan's geofence, as QGroundControl reads it: one exclusion polygon, [lat, lon] vertices.
out = Path(tempfile.mkdtemp(prefix="uavplan-gallery-")) / "fenced.plan"
export.write_qgc_plan(result, earth, out, altitude=10.0, geofence=zones)
print(json.dumps(json.loads(out.read_text())["geoFence"], indent=1)[:400], "...")
print("read back:", export.load_qgc_plan(out).geofence[0].inclusion)
