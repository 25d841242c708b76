"""A per-arm planner cache: what it caches is what a fresh one computes, and plans do not depend on reuse."""

import numpy as np
import pinocchio as pin
from conftest import PULL_BAR_STANDOFF_M, SLIP_DOOR

from execute.environment import EnvironmentSettings
from execute.planner import plan
from execute.planner_cache import PlannerCache
from execute.settings import PlanSettings


def test_seed_library_is_deterministic_and_its_poses_are_forward_kinematics(panda):
    first, second = PlannerCache(panda, seed_count=64), PlannerCache(panda, seed_count=64)
    Q, P, R = first.seed_library()
    assert np.array_equal(Q, second.seed_library()[0]) and first.seed_library()[0] is Q
    np.testing.assert_array_equal(Q[0], panda.q_reference)
    assert np.all(Q >= panda.lower_limits) and np.all(Q <= panda.upper_limits)
    data = panda.model.createData()
    for k in (0, 17, 63):
        pin.framesForwardKinematics(panda.model, data, Q[k])
        oMtool = data.oMf[panda.tool_frame_id]
        np.testing.assert_allclose(P[k], oMtool.translation, atol=1e-9)
        np.testing.assert_allclose(R[k], oMtool.rotation, atol=1e-9)


def test_diff_ik_is_kept_per_tolerance():
    from robots.arms import load_arm

    cache = PlannerCache(load_arm("panda"), seed_count=8)
    assert cache.diff_ik(2e-3, 1.0) is cache.diff_ik(2e-3, 1.0)
    assert cache.diff_ik(1e-3, 1.0) is not cache.diff_ik(2e-3, 1.0)


def test_a_reused_cache_plans_what_a_fresh_one_plans(panda, door_result, drawer_result):
    shared = PlannerCache(panda)
    door, drawer = door_result(**SLIP_DOOR), drawer_result()   # a door slip can open (conftest.SLIP_DOOR)
    settings = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=PULL_BAR_STANDOFF_M))
    plan(drawer, panda, "rigid", cache=shared)          # something else first
    reused = plan(door, panda, "slip", settings, cache=shared).to_dict()
    fresh = plan(door, panda, "slip", settings, cache=PlannerCache(panda)).to_dict()
    assert reused["feasible"] and fresh["feasible"]
    np.testing.assert_array_equal(np.asarray(reused["q"]), np.asarray(fresh["q"]))
