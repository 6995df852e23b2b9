"""Maps in and out: the MovingAI benchmark readers (:mod:`.movingai`), the 2D block maps of
methods 1 and 2 (:mod:`.blocks`), the 3D terrain of method 3 (:mod:`.terrain`), and the maps
robots produce: ROS ``map_server`` maps (:mod:`.ros`), maps in ROS 2 bags (:mod:`.bag`),
OctoMap files (:mod:`.octomap`) and elevation models (:mod:`.elevation`). Those need extras
(``ros``, ``ros2``, ``octomap``, ``dem``), imported when called."""
from . import bag, blocks, elevation, movingai, octomap, ros, terrain
from .bag import read_bag_map
from .blocks import PAPER_KINDS, PAPER_SIZES, paper_2d, random_2d
from .elevation import Dem, TerrainMap, load_dem, terrain_from_heights
from .movingai import Scenario, load_movingai, load_movingai_scenarios, movingai_dir, movingai_dir_searched
from .octomap import OctoMap, load_octomap
from .ros import RosMap, load_ros_map, occupancy_costs
from .terrain import paper_3d, paper_3d_queries, paper_3d_surface

__all__ = [
    "Dem",
    "OctoMap",
    "PAPER_KINDS",
    "PAPER_SIZES",
    "RosMap",
    "Scenario",
    "TerrainMap",
    "bag",
    "blocks",
    "elevation",
    "load_dem",
    "load_movingai",
    "load_movingai_scenarios",
    "load_octomap",
    "load_ros_map",
    "movingai",
    "movingai_dir",
    "movingai_dir_searched",
    "occupancy_costs",
    "octomap",
    "paper_2d",
    "paper_3d",
    "paper_3d_queries",
    "paper_3d_surface",
    "random_2d",
    "read_bag_map",
    "ros",
    "terrain",
    "terrain_from_heights",
]
