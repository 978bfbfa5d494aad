"""Bad input raises a Python exception that says what is wrong; nothing crashes."""
import math

import numpy as np
import pytest

import pegnav


def test_unknown_config_key(nearest_config):
    with pytest.raises(pegnav.Error, match="frontier_policy.bogus"):
        pegnav.Navigator(nearest_config, ["frontier_policy.bogus=1"])
    with pytest.raises(pegnav.Error, match="frontier_policy.bogus"):
        pegnav.Env(nearest_config, difficulty="easy", overrides=["frontier_policy.bogus=1"])
    with pytest.raises(pegnav.Error, match="max_speed"):
        pegnav.Env(nearest_config, difficulty="easy", overrides=["max_speed=-3"])
    with pytest.raises(pegnav.Error, match="w_path"):
        pegnav.Env(nearest_config, difficulty="easy", overrides=["training.w_path=5"])


def test_missing_config_and_map(nearest_config, tmp_path):
    with pytest.raises(pegnav.Error, match="no_such.yaml"):
        pegnav.Navigator(str(tmp_path / "no_such.yaml"))
    with pytest.raises(pegnav.Error, match="no such file or folder"):
        pegnav.Env(nearest_config, maps=str(tmp_path / "missing"))
    with pytest.raises(pegnav.Error, match="no .png or .pgm"):
        pegnav.Env(nearest_config, maps=str(tmp_path))
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"not a png")
    env = pegnav.Env(nearest_config, maps=[str(bad)])
    with pytest.raises(pegnav.Error, match="broken.png"):
        env.reset()
    with pytest.raises(pegnav.Error, match="difficulty"):
        pegnav.Env(nearest_config, difficulty="impossible")
    with pytest.raises(pegnav.Error):
        pegnav.sim.generate("impossible")
    with pytest.raises(TypeError, match="maps"):
        pegnav.Env(nearest_config, maps=3)


def test_bad_actions(nearest_config):
    env = pegnav.Env(nearest_config, difficulty="easy")
    with pytest.raises(ValueError, match="reset"):
        env.step(0)
    obs, _ = env.reset(seed=1)
    n = len(obs["frontier_indices"])
    with pytest.raises(IndexError, match="out of range"):
        env.step(n)
    with pytest.raises(IndexError, match="out of range"):
        env.step(-1)
    with pytest.raises(TypeError, match="integer"):
        env.step(0.5)
    with pytest.raises(TypeError, match="integer"):
        env.step("0")
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)
    env.step(np.int64(0))  # NumPy integers are fine
    venv = pegnav.VectorEnv(2, nearest_config, difficulty="easy")
    venv.reset()
    with pytest.raises(ValueError, match="expected 2 actions"):
        venv.step([0])
    with pytest.raises(IndexError, match=r"actions\[1\]"):
        venv.step([0, 10000])
    with pytest.raises(ValueError, match="n: must be"):
        pegnav.VectorEnv(0, nearest_config, difficulty="easy")


def test_bad_navigator_input(nearest_config):
    nav = pegnav.Navigator(nearest_config)
    ranges = np.full(720, np.inf, dtype=np.float32)
    with pytest.raises(pegnav.Error, match="reset"):
        nav.step((1, 1, 0), ranges, -math.pi, math.pi / 360, 0.0, 16.0, 0.0)
    with pytest.raises(ValueError, match="goals"):
        nav.reset((1, 1, 0), [], (0, 0, 10, 10), 0.1)
    with pytest.raises(ValueError, match=r"goals\[0\]\[1\]: not finite"):
        nav.reset((1, 1, 0), [(5, float("nan"))], (0, 0, 10, 10), 0.1)
    with pytest.raises(ValueError, match="start"):
        nav.reset((1, 1), [(5, 5)], (0, 0, 10, 10), 0.1)
    with pytest.raises(ValueError, match="extent"):
        nav.reset((1, 1, 0), [(5, 5)], (0, 0, -10, 10), 0.1)
    with pytest.raises(ValueError, match="resolution"):
        nav.reset((1, 1, 0), [(5, 5)], (0, 0, 10, 10), 0.0)
    with pytest.raises(pegnav.Error, match="outside"):
        nav.reset((1, 1, 0), [(50, 5)], (0, 0, 10, 10), 0.1)
    nav.reset((1, 1, 0), [(8, 8)], (0, 0, 10, 10), 0.1)
    with pytest.raises(TypeError, match="int64"):
        nav.step((1, 1, 0), np.zeros(720, dtype=np.int64), -math.pi, math.pi / 360, 0, 16, 0)
    with pytest.raises(ValueError, match="1-D"):
        nav.step((1, 1, 0), np.zeros((2, 360), dtype=np.float32), -math.pi, math.pi / 360, 0, 16, 0)
    with pytest.raises(ValueError, match=r"pose\[2\]: not finite"):
        nav.step((1, 1, float("nan")), ranges, -math.pi, math.pi / 360, 0, 16, 0)
    with pytest.raises(pegnav.Error, match="negative|ranges"):
        nav.step((1, 1, 0), np.full(720, -1.0), -math.pi, math.pi / 360, 0, 16, 0)
    with pytest.raises(pegnav.Error, match="angle"):
        nav.step((1, 1, 0), ranges, float("nan"), math.pi / 360, 0, 16, 0)
    # After all that, the navigator still works (NaN ranges mean "no return", as in ROS).
    r = nav.step((1, 1, 0), np.full(720, np.nan), -math.pi, math.pi / 360, 0, 16, 0)
    assert r.state == "driving"
    r = nav.step((1, 1, 0), ranges.astype(np.float64), -math.pi, math.pi / 360, 0, 16, 0.1)
    assert r.state == "driving"
