import pathlib

import pytest

CONFIGS = pathlib.Path(__file__).parent / "configs"


@pytest.fixture
def nearest_config():
    return str(CONFIGS / "nearest_waypoint.yaml")


@pytest.fixture
def kinematic_config():
    return str(CONFIGS / "random_kinematic.yaml")
