"""The paper's tables and the studies beyond it, one module per method, and the runner behind
``uavplan reproduce``.

- :mod:`.method1`: Tables 1-3 (:func:`table1` .. :func:`table3`), statistics over seeded random
  maps, an ablation.
- :mod:`.method2`: Tables 4-7, the claims of Tables 6-7, the fusion among moving obstacles,
  traditional against improved potential fields.
- :mod:`.method3`: Tables 8-11, their claims, the adaptive weight's beta, the MovingAI 3D
  optima, the 500^3 performance.
- :mod:`.baselines`: beyond the paper's comparisons, Theta*, Lazy Theta*, the optimal path,
  Anya's shortest length and OMPL's planners beside methods 1 and 3.
- :mod:`.mission`: beyond the paper, from a ROS map or an OctoMap to mission files.
- :mod:`.risk`: beyond the paper, ground risk against path length on a cost grid.
- :mod:`.unknown`: beyond the paper, the flight into the unknown (D* Lite against A* and JPS).
- :mod:`.table`: the :class:`Table` every experiment returns, run settings, progress;
  :mod:`.claims`: the paper's claims and their verdicts; :mod:`.runner`: the runner.
"""
from . import baselines, claims, method1, method2, method3, mission, risk, runner, table, unknown
from .claims import Claim, claims_markdown, load_claims, verdict
from .method1 import ablation, best_of, statistics, table1, table2, table3
from .method2 import table4, table5, table6, table7
from .method3 import table8, table9, table10, table11
from .runner import REPORTS, Reproduction, reproduce, reproduce_seeds
from .table import MeanStd, Progress, Settings, Size, Table

__all__ = [
    "REPORTS",
    "Claim",
    "MeanStd",
    "Progress",
    "Reproduction",
    "Settings",
    "Size",
    "Table",
    "ablation",
    "baselines",
    "best_of",
    "claims",
    "claims_markdown",
    "load_claims",
    "method1",
    "method2",
    "method3",
    "mission",
    "reproduce",
    "reproduce_seeds",
    "risk",
    "runner",
    "statistics",
    "table",
    "table1",
    "table2",
    "table3",
    "table4",
    "table5",
    "table6",
    "table7",
    "table8",
    "table9",
    "table10",
    "table11",
    "unknown",
    "verdict",
]
