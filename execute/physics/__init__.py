"""Plans tried in contact physics (MuJoCo, the optional extra ``slipkit[physics]``).

    from execute.physics import rollout
    answer = rollout(result, trajectory)            # dicts: contract §3 and §4
    print(answer.summary()); answer.success, answer.reasons

Modules, in the order of the data flow:

- :mod:`execute.physics.settings` contact settings, handle, tolerances;
- :mod:`execute.physics.planned` the planned motion (forward kinematics of ``q``);
- :mod:`execute.physics.mechanism` the door, crank, drawer or block the result describes;
- :mod:`execute.physics.scene` the MuJoCo model (hand mode); :mod:`execute.physics.arm` arm mode;
- :mod:`execute.physics.simulate`, :mod:`execute.physics.probes` stepping and recording;
- :mod:`execute.physics.creep` the residual creep, measured with every rollout;
- :mod:`execute.physics.trial` the rollout; :mod:`execute.physics.figures`,
  :mod:`execute.physics.verdict`, :mod:`execute.physics.summary` the answer;
- :mod:`execute.physics.formulas`, :mod:`execute.physics.sweep` the grip window, measured.

Names load on first use: importing the package loads neither numpy nor MuJoCo.
"""

from slipkit.core.lazy import lazy_attributes

_EXPORTS = {
    "rollout": "execute.physics.trial",
    "Rollout": "execute.physics.trial",
    "RolloutSettings": "execute.physics.settings",
    "sweep_grip": "execute.physics.sweep",
}

__getattr__, __dir__ = lazy_attributes(__name__, _EXPORTS)
