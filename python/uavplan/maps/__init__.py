"""Maps in and out: the MovingAI benchmark readers (:mod:`.movingai`), the 2D block maps of
methods 1 and 2 (:mod:`.blocks`) and the 3D terrain of method 3 (:mod:`.terrain`)."""
from . import blocks, movingai, terrain
from .blocks import PAPER_KINDS, PAPER_SIZES, paper_2d, random_2d
from .movingai import Scenario, load_movingai, load_movingai_scenarios, movingai_dir
from .terrain import paper_3d, paper_3d_queries, paper_3d_surface

__all__ = [
    "PAPER_KINDS",
    "PAPER_SIZES",
    "Scenario",
    "blocks",
    "load_movingai",
    "load_movingai_scenarios",
    "movingai",
    "movingai_dir",
    "paper_2d",
    "paper_3d",
    "paper_3d_queries",
    "paper_3d_surface",
    "random_2d",
    "terrain",
]
