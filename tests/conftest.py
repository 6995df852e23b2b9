"""Shared test setup: tests/ on sys.path for the helper modules, the MovingAI maps fixture, and
hypothesis derandomized under CI (CI=true): a landing is judged on the same examples every run,
while a developer's run keeps drawing new ones."""

import os
import sys
from pathlib import Path

import pytest
from hypothesis import settings
from uavplan.maps import movingai_dir, movingai_dir_searched

settings.register_profile("ci", derandomize=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

sys.path.insert(0, str(Path(__file__).resolve().parent))
pytest.register_assert_rewrite("pathcheck")


@pytest.fixture(scope="session")
def movingai() -> Path:
    """The MovingAI benchmark folder (holding 2d/ and 3d/).

    Skips the test when it is missing, or fails it if UAVPLAN_REQUIRE_MAPS=1 (CI).
    """
    directory = movingai_dir()
    if directory is None or not ((directory / "2d").is_dir() and (directory / "3d").is_dir()):
        found = "" if directory is None else f" ({directory} has no 2d/ and 3d/)"
        message = f"MovingAI maps not found{found}: {movingai_dir_searched()}"
        if os.environ.get("UAVPLAN_REQUIRE_MAPS") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return directory
