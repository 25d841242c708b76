"""ROS messages rebuilt from what slipkit wrote, with rosbags' typestore: exactly the
message's fields, each of its type, serialized and read back through CDR."""

from __future__ import annotations

import numpy as np
from rosbags.typesys.store import Nodetype

from execute.export import RosFrames

_NUMPY = {"float64": np.float64, "float32": np.float32, "int8": np.int8, "uint8": np.uint8,
          "int16": np.int16, "uint16": np.uint16, "int32": np.int32, "uint32": np.uint32,
          "int64": np.int64, "uint64": np.uint64, "byte": np.uint8, "char": np.uint8}


def _base(name: str, value):
    if name == "string":
        assert isinstance(value, str), value
        return value
    if name == "bool":
        assert isinstance(value, bool), value
        return value
    if name.startswith("float"):
        assert isinstance(value, float), f"{value!r} is not written as a float"
        return value
    assert isinstance(value, int) and not isinstance(value, bool), value
    return value


def _field(store, description, value):
    kind, detail = description
    if kind == Nodetype.BASE:
        return _base(detail[0], value)
    if kind == Nodetype.NAME:
        return build(store, detail, value)
    element, _ = detail
    assert isinstance(value, list), value
    if element[0] == Nodetype.BASE and element[1][0] in _NUMPY:
        return np.array([_base(element[1][0], v) for v in value], dtype=_NUMPY[element[1][0]])
    return [_field(store, element, v) for v in value]


def build(store, msgtype: str, value: dict):
    """The message ``msgtype`` from the plain mapping ``value``: every field the
    message defines and no other (asserted), each checked for its type."""
    _, fields = store.fielddefs[msgtype]
    names = [name for name, _ in fields]
    assert isinstance(value, dict) and list(value) == names, (msgtype, list(value), names)
    return store.types[msgtype](**{name: _field(store, d, value[name]) for name, d in fields})


def round_trip(store, message, msgtype: str):
    """``message`` serialized as CDR and read back (what a ROS 2 node would receive)."""
    return store.deserialize_cdr(store.serialize_cdr(message, msgtype), msgtype)


FRAMES = RosFrames("panda_link0", {"position": [0.1, 0.2, 0.0], "quaternion": [0, 0, 0, 1]}, "panda",
                   stamp_ns=1_765_850_000_123_456_789)


def trajectory_data(n=7, joints=3):
    """A trajectory's JSON form with random joints at uneven times."""
    rng = np.random.default_rng(0)
    t = np.cumsum(np.r_[0.0, rng.uniform(0.01, 0.4, n - 1)])
    q = rng.normal(size=(n, joints))
    return {"robot": "panda", "strategy": "slip", "feasible": True,
            "joint_names": [f"j{i + 1}" for i in range(joints)],
            "t": t.tolist(), "q": q.tolist(), "qd": (2 * q).tolist(), "qdd": (3 * q).tolist(),
            "grip_force_N": np.linspace(5, 6, n).tolist(),
            "base_placement": {"position": [0.1, 0.2, 0.0], "quaternion": [0, 0, 0, 1]},
            "tool": {"frame": "panda_hand", "position": [0, 0, 0.1034], "quaternion": [0, 0, 0, 1]}}
