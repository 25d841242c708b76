"""TOPP-RA on sampled joint paths (execute.topp_ra): against toppra's own algorithm and closed forms."""

import numpy as np
import pytest
from toppra import algorithm, constraint

from execute.topp_ra import RampedVelocity, SampledPath, SeidelTOPPRA, augmented_path, joint_constraints, squared_path_speed


def _random_path(seed, samples=201, joints=3):
    """A smooth joint path (sines of random amplitude, frequency and phase), up to about 0.5 rad/s."""
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 2.0, samples)
    amplitude, frequency, phase = (rng.uniform(0.05, 0.2, joints), rng.uniform(1.0, 3.0, joints),
                                   rng.uniform(0, np.pi, joints))
    Q = amplitude * np.sin(frequency * s[:, None] + phase)
    dq = amplitude * frequency * np.cos(frequency * s[:, None] + phase)
    return s, augmented_path(s, Q, dq, -frequency**2 * Q)


def _toppras_own(constraints, path, grid, ends):
    """toppra's TOPPRA, as the package builds and runs it: s' at the grid points or None."""
    instance = algorithm.TOPPRA(constraints, path, gridpoints=grid, parametrizer="ParametrizeConstAccel",
                                solver_wrapper="seidel")
    return instance.compute_parameterization(*ends)[1]


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("ends", [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)])
def test_path_speeds_are_toppras_own_to_the_bit(seed, ends):
    """SeidelTOPPRA.path_speeds (toppra's reachability analysis without its per-stage Python)
    gives toppra's compute_parameterization's speeds exactly, or fails where it fails."""
    s, path = _random_path(seed)
    rng = np.random.default_rng(100 + seed)
    velocity, acceleration = rng.uniform(0.2, 0.6, 3), rng.uniform(0.5, 3.0, 3)
    constraints = joint_constraints(tuple(velocity), tuple(acceleration))
    if seed % 2:  # with the ramp's varying bound near the ends
        ramp = np.clip(np.minimum(s, s[-1] - s) * 5.0, 1e-12, 1.0)
        constraints = [RampedVelocity(constraints[0], s, ramp), constraints[1]]
    grid = np.unique(np.r_[s[::3], s[-1]]) if seed % 3 else s
    theirs = _toppras_own(constraints, path, grid, ends)
    ours = SeidelTOPPRA(constraints, path, grid).path_speeds(*ends)
    if theirs is None or not np.all(np.isfinite(theirs)):
        assert ours is None
    else:
        np.testing.assert_array_equal(ours, theirs)
        assert ours[0] == ends[0] and ours.max() > 0.05


class _CountingSolver:
    """A seidel wrapper that counts its LPs."""

    def __init__(self, wrapper):
        self.wrapper, self.lps = wrapper, 0

    def solve_stagewise_optim(self, *args):
        self.lps += 1
        return self.wrapper.solve_stagewise_optim(*args)

    def get_deltas(self):
        return self.wrapper.get_deltas()


def _solve(constraints, path, grid, ends, previous=None):
    solver = SeidelTOPPRA(constraints, path, grid)
    solver.solver_wrapper = _CountingSolver(solver.solver_wrapper)
    return solver.path_speeds(*ends, previous=previous), solver


@pytest.mark.parametrize("seed", range(10))
def test_a_refined_grid_started_from_the_previous_solve_is_a_whole_solve(seed):
    """Refining a grid where the previous solve's samples exceeded a limit (as retime does)
    and starting from what that solve found gives the whole solve's speeds (to rounding:
    the solver's warm start after a degenerate LP), with fewer LPs: the stages before and
    after the refined stretch are not solved again."""
    s, path = _random_path(seed, samples=301)
    rng = np.random.default_rng(200 + seed)
    constraints = joint_constraints(tuple(rng.uniform(0.15, 0.4, 3)), tuple(rng.uniform(0.3, 2.0, 3)))
    ends = (0.0, 0.0)
    coarse = np.arange(0, 301, 6)
    refined = coarse
    for _ in range(3):  # three refinements in turn, each starting from the last
        first, previous = _solve(constraints, path, s[refined], ends)
        assert first is not None and np.mean(first < 0.999) >= 0.1  # slower than demonstrated in places
        centre = rng.integers(20, 280)
        refined = np.union1d(refined, np.arange(centre - 12, centre + 13))
        whole, whole_solver = _solve(constraints, path, s[refined], ends)
        reused, reused_solver = _solve(constraints, path, s[refined], ends, previous.reachability)
        np.testing.assert_allclose(reused, whole, rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(reused_solver.reachability.upper, whole_solver.reachability.upper,
                                   rtol=1e-13, atol=1e-15)
        assert reused_solver.solver_wrapper.lps < whole_solver.solver_wrapper.lps


def test_a_start_speed_out_of_reach_fails_as_toppra_fails():
    # Demonstrated 10x faster than the velocity limit allows: starting at s' = 1 is not controllable.
    s = np.linspace(0.0, 1.0, 51)
    Q = (5.0 * s)[:, None]
    path = augmented_path(s, Q, np.full_like(Q, 5.0), np.zeros_like(Q))
    constraints = joint_constraints((0.5,), (2.0,))
    assert _toppras_own(constraints, path, s, (1.0, 0.0)) is None
    assert SeidelTOPPRA(constraints, path, s).path_speeds(1.0, 0.0) is None
    assert squared_path_speed(path, s, (np.array([0.5]), np.array([2.0])), (1.0, 0.0)) == (None, None)


def test_a_straight_joint_path_is_timed_bang_bang():
    """One joint along a straight line (q' = c, q'' = 0) under constant limits: the time-optimal
    rest-to-rest motion accelerates at a, cruises at v and brakes at a, s'^2 = min(2 (a/c) s,
    (v/c)^2, 2 (a/c) (S - s)), and takes T = L / v + v / a."""
    length, v, a, demonstrated = 2.0, 1.0, 4.0, 0.5
    c = length / demonstrated
    s = np.linspace(0.0, demonstrated, 1001)
    Q = (c * s)[:, None]
    path = augmented_path(s, Q, np.full_like(Q, c), np.zeros_like(Q))
    x, _ = squared_path_speed(path, s, (np.array([v]), np.array([a])))
    expected = np.minimum.reduce([2 * a / c * s, np.full_like(s, (v / c) ** 2), 2 * a / c * (s[-1] - s)])
    np.testing.assert_allclose(x, expected, rtol=0, atol=1e-3 * (v / c) ** 2)
    sd = np.sqrt(x)
    duration = np.sum(2 * np.diff(s) / (sd[1:] + sd[:-1]))
    assert duration == pytest.approx(length / v + v / a, rel=2e-3)


def test_sampled_path_at_samples_is_its_values_and_interpolates_between():
    s = np.array([0.0, 0.5, 1.5, 2.0])
    Q = np.column_stack([s**2, -s])
    path = SampledPath(s, Q, 2 * Q, 3 * Q)
    np.testing.assert_array_equal(path(s[[0, 2, 3]], 1), 2 * Q[[0, 2, 3]])
    np.testing.assert_allclose(path(np.array([1.0]))[0], [(0.25 + 2.25) / 2, -1.0])
    assert path.dof == 2 and np.array_equal(path.path_interval, [0.0, 2.0])


def test_ramped_velocity_bound_is_toppras_varying_limit_of_the_s_coordinate():
    """The ramp as one vectorised bound gives what toppra's JointVelocityConstraintVarying
    (a velocity limit of the augmented "s" coordinate varying along the path) gives."""

    from execute.topp_ra import RampedVelocity, SampledPath, joint_constraints

    rng = np.random.default_rng(3)
    s = np.linspace(0.0, 2.0, 41)
    Q = np.cumsum(rng.normal(0, 0.05, (41, 3)), axis=0)
    dq, ddq = np.gradient(Q, s, axis=0), np.zeros_like(Q)
    path = SampledPath(s, np.column_stack([Q, s]), np.column_stack([dq, np.ones(41)]),
                        np.column_stack([ddq, np.zeros(41)]))
    velocity = np.array([0.4, 0.5, 0.6])
    ramp = np.clip(rng.uniform(0.0, 1.5, 41), 1e-12, 1.0)
    limits = np.column_stack([-np.r_[velocity, 1.0], np.r_[velocity, 1.0]])

    def varying(at):
        out = limits.copy()
        out[-1] = np.array([-1.0, 1.0]) * np.interp(at, s, np.sqrt(ramp))
        return out

    grid = s[::2]
    expected = constraint.JointVelocityConstraintVarying(varying).compute_constraint_params(path, grid)[-1]
    ours = RampedVelocity(joint_constraints(tuple(velocity), (1.0, 1.0, 1.0))[0], s, ramp)
    got = ours.compute_constraint_params(path, grid)[-1]
    # toppra's varying limit passes through single precision (~1e-7); ours stays in double.
    np.testing.assert_allclose(got, expected, rtol=1e-6, atol=1e-12)
    assert (got[:, 1] < 1.0).any()  # the ramp binds somewhere, the joints elsewhere


def test_seidel_toppra_built_directly_is_toppras_own():
    """SeidelTOPPRA (the solver wrapper built without toppra's look-up of optional
    solvers) gives the same path speeds as toppra's TOPPRA with solver_wrapper="seidel"."""
    from toppra import algorithm

    from execute.topp_ra import SampledPath, SeidelTOPPRA, joint_constraints

    s = np.linspace(0.0, 1.0, 51)
    Q = np.column_stack([np.sin(3 * s), s**2, np.cos(2 * s)])
    dq = np.column_stack([3 * np.cos(3 * s), 2 * s, -2 * np.sin(2 * s)])
    ddq = np.column_stack([-9 * np.sin(3 * s), 2 * np.ones_like(s), -4 * np.cos(2 * s)])
    ones, zeros = np.ones((51, 1)), np.zeros((51, 1))  # and the augmented "s" coordinate
    path = SampledPath(s, np.hstack([Q, s[:, None]]), np.hstack([dq, ones]), np.hstack([ddq, zeros]))
    constraints = joint_constraints((1.0, 1.5, 2.0), (2.0, 3.0, 4.0))
    theirs = algorithm.TOPPRA(constraints, path, gridpoints=s, parametrizer="ParametrizeConstAccel",
                              solver_wrapper="seidel").compute_parameterization(0.0, 0.0)[1]
    ours = SeidelTOPPRA(constraints, path, s).compute_parameterization(0.0, 0.0)[1]
    np.testing.assert_array_equal(ours, theirs)
    assert ours[0] == 0.0 and ours.max() > 0.1
