"""Fixtures of the physics tests: the toaster demo's plans (simulated, recognized and planned
once per session through the front door, as ``slipkit demo`` does), skipped without MuJoCo."""

from __future__ import annotations

import pytest

pytest.importorskip("mujoco", reason="the physics extra is not installed: pip install 'slipkit[physics]'")


@pytest.fixture(scope="session")
def toaster():
    """``{"result": dict, "rigid": dict, "slip": dict}``: the demo's result and plans on the Panda."""
    import slipkit
    from recognize.readers.recording import recording_from_columns
    from recognize.simulation.scenario import toaster_door_slip

    demonstration = slipkit.simulate(toaster_door_slip(), 0)
    recording = recording_from_columns(demonstration.columns, demonstration.geometry, path="<simulated>")
    result = slipkit.recognize(recording).result
    comparison = slipkit.compare(result, slipkit.load_arm("panda"), strategies=("rigid", "slip"))
    plans = {s: tr.to_dict() for s, tr in comparison.trajectories.items()}
    assert plans["rigid"]["feasible"] and plans["slip"]["feasible"]
    return {"result": result, **plans}


@pytest.fixture(scope="session")
def toaster_rollouts(toaster):
    """The two plans' rollouts as written (hand mode)."""
    from execute.physics import rollout

    return {s: rollout(toaster["result"], toaster[s]) for s in ("rigid", "slip")}
