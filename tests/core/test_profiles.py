"""The minimum-jerk profile against its closed-form derivatives (finite differences)."""

import numpy as np

from slipkit.core.profiles import minimum_jerk


def test_minimum_jerk_goes_from_rest_to_rest_symmetrically():
    tau = np.linspace(0.0, 1.0, 2001)
    s = minimum_jerk(tau)
    assert s[0] == 0.0 and s[-1] == 1.0 and np.all(np.diff(s) >= 0)
    np.testing.assert_allclose(s + s[::-1], 1.0, atol=1e-12)          # odd about the midpoint
    h = tau[1] - tau[0]
    velocity = np.gradient(s, h)
    acceleration = np.gradient(velocity, h)
    np.testing.assert_allclose(velocity, 30 * tau**2 * (1 - tau) ** 2, atol=1e-5)
    inner = slice(2, -2)  # np.gradient is one-sided at the ends
    np.testing.assert_allclose(acceleration[inner], (60 * tau * (1 - tau) * (1 - 2 * tau))[inner], atol=1e-4)
    assert abs(velocity[0]) < 1e-5 and abs(velocity[-1]) < 1e-5        # from rest, to rest
    assert np.argmax(velocity) == 1000 and abs(velocity.max() - 1.875) < 1e-5
    assert minimum_jerk(-1.0) == 0.0 and minimum_jerk(2.0) == 1.0     # clipped outside [0, 1]
