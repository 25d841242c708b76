"""A copy of a JSON document with one key changed or removed, for tests of the checks
that read results and trajectories (``tests/core/test_validation.py``, ``test_result.py``)."""

import copy


def changed(document, key, value):
    """``document`` deep-copied with ``key`` (dotted, list indices as digits) set to
    ``value``, or removed when ``value`` is ``KeyError``."""
    document = copy.deepcopy(document)
    *path, last = key.split(".")
    target = document
    for part in path:
        target = target[part]
    if value is KeyError:
        del target[last]
    else:
        target[last] = value
    return document
