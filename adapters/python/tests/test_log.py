"""pegnav's messages in Python: pegnav.set_log_handler."""
import sys

import pytest

import pegnav


def test_messages_reach_the_handler_by_level(kinematic_config):
    seen = []
    try:
        pegnav.set_log_handler(lambda level, m: seen.append((level, m)), "note")
        # The kinematic config in waypoint fidelity: compose swaps the controller and says so.
        pegnav.Navigator(kinematic_config, ["fidelity=waypoint"])
        assert len(seen) == 1
        assert seen[0][0] == "note"
        assert "motion_controller" in seen[0][1] and "waypoint" in seen[0][1]

        seen.clear()
        pegnav.set_log_handler(lambda level, m: seen.append((level, m)), "debug")
        pegnav.Navigator(kinematic_config)
        assert any(level == "debug" and "frontier_policy: random" in m for level, m in seen)

        seen.clear()
        pegnav.set_log_handler(None)
        pegnav.Navigator(kinematic_config, ["fidelity=waypoint"])
        assert seen == []
    finally:
        pegnav.set_log_handler(None)


def test_a_failing_handler_does_not_break_the_call(kinematic_config, monkeypatch):
    def broken(level, message):
        raise RuntimeError("handler bug")

    caught = []
    monkeypatch.setattr(sys, "unraisablehook", caught.append)
    try:
        pegnav.set_log_handler(broken)
        nav = pegnav.Navigator(kinematic_config, ["fidelity=waypoint"])
        assert nav is not None
        assert len(caught) == 1 and "handler bug" in str(caught[0].exc_value)
    finally:
        pegnav.set_log_handler(None)


def test_handler_arguments_are_checked():
    with pytest.raises(ValueError, match="level: 'loud' is not one of"):
        pegnav.set_log_handler(print, "loud")
    with pytest.raises(TypeError, match="handler: must be callable or None"):
        pegnav.set_log_handler(3)
