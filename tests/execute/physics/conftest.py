"""Fixtures of the physics tests (skipped without MuJoCo): the toaster demo's rollouts.
The plans themselves are ``toaster`` in tests/conftest.py."""

from __future__ import annotations

import pytest

pytest.importorskip("mujoco", reason="the physics extra is not installed: pip install 'slipkit[physics]'")


@pytest.fixture(scope="session")
def toaster_rollouts(toaster):
    """The two plans' rollouts as written (hand mode)."""
    from execute.physics import rollout

    return {s: rollout(toaster["result"], toaster[s]) for s in ("rigid", "slip")}
