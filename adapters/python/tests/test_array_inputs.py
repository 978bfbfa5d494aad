"""Property test of Navigator.step's inputs (docs/reliability.md, "The Python binding's
inputs"): random dtypes, shapes, strides and contents of `ranges` (NaN, inf, negative, huge),
and random pose and scan numbers (NaN, inf, wrong length, wrong type). Every call either
returns a command with a finite (v, w) and a known state, or raises TypeError, ValueError or
pegnav.Error with a message naming the argument. The validation lives in the pybind11 module
(it reads Python objects), so it is exercised from Python rather than by a libFuzzer target."""
import math

import numpy as np
import pytest

import pegnav

DTYPES = [np.float16, np.float32, np.float64, np.longdouble, np.int32, np.int64, np.uint8,
          np.bool_, np.complex64, object]
ARGUMENTS = ("ranges", "pose", "angle", "range_min", "range_max", "stamp", "scan")
SPECIAL = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e30, -1e-30, 5.0]


def random_ranges(rng):
    n = int(rng.integers(0, 1500))
    values = rng.uniform(0.0, 20.0, size=n)
    if n and rng.random() < 0.5:
        idx = rng.integers(0, n, size=int(rng.integers(1, 8)))
        values[idx] = rng.choice(SPECIAL, size=idx.size)
    shape = rng.integers(0, 10)  # 4..9: 1-D as it is
    if shape == 1:
        values = values.reshape(1, n)
    elif shape == 2:
        values = np.float64(values[0]) if n else np.float64(1.0)  # 0-d
    elif shape == 3:
        values = values[::2]  # not contiguous once typed
    # Half of the arrays have a dtype the binding takes, so that steps are accepted too.
    dtype = DTYPES[int(rng.integers(1, 3))] if rng.random() < 0.5 else \
        DTYPES[int(rng.integers(0, len(DTYPES)))]
    with np.errstate(all="ignore"):
        a = np.asarray(values).astype(dtype)
    if rng.random() < 0.1:
        return a.tolist()  # a list, not an array
    return a


def random_number(rng, plausible):
    r = rng.random()
    if r < 0.05:
        return SPECIAL[int(rng.integers(0, len(SPECIAL)))]
    if r < 0.06:
        return "1.0"
    return plausible


def random_pose(rng):
    r = rng.random()
    if r < 0.05:
        return (1.0, 1.0)
    if r < 0.08:
        return None
    pose = [random_number(rng, 1.0 + rng.uniform(-0.2, 0.2)), random_number(rng, 1.0),
            random_number(rng, rng.uniform(-3, 3))]
    return np.array(pose, dtype=object) if rng.random() < 0.1 else tuple(pose)


def names_an_argument(message):
    return any(a in message for a in ARGUMENTS)


def test_random_step_inputs_are_refused_with_a_message_or_give_a_finite_command(nearest_config):
    rng = np.random.default_rng(20261216)
    nav = pegnav.Navigator(nearest_config)
    accepted = refused = 0
    for trial in range(400):
        if trial % 25 == 0 or nav.state != "driving":
            nav.reset((1, 1, 0), [(8, 8)], (0, 0, 10, 10), 0.1)
        ranges = random_ranges(rng)
        args = (random_pose(rng), ranges, random_number(rng, -math.pi),
                random_number(rng, math.pi / 360), random_number(rng, 0.0),
                random_number(rng, 16.0), random_number(rng, 0.1 * trial))
        try:
            r = nav.step(*args)
        except (TypeError, ValueError, pegnav.Error) as e:
            refused += 1
            assert names_an_argument(str(e)), f"trial {trial}: {type(e).__name__}: {e}"
            continue
        accepted += 1
        assert r.state in ("driving", "reached", "failed"), f"trial {trial}: {r.state}"
        assert math.isfinite(r.v) and math.isfinite(r.w), f"trial {trial}: ({r.v}, {r.w})"
    print(f"accepted {accepted}, refused {refused}")
    # Both kinds of outcome occurred: the test exercised refusals and steps.
    assert accepted > 20 and refused > 20, (accepted, refused)
