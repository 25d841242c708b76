"""A physics rollout's verdict (``slipkit rollout``'s JSON), read defensively.

The lesson needs little of it: per rollout, ``success`` (bool), ``reasons``
(list of strings, or one string), its figures, and ``strategy`` to place it
beside its plan. The figures are the ``figures`` object, or else (as
``slipkit rollout`` writes them, beside ``success``) the rollout's other keys,
less its time series and set-up (:data:`NOT_FIGURES`); a figure that is an
object shows its scalar members (``turn_in_hand_deg error_max``). Accepted shapes:

- one rollout: ``{"strategy": "slip", "success": true, "reasons": [...], "figures": {...}}``;
- several: ``{"rollouts": [ROLLOUT, ...]}`` or ``{"rigid": ROLLOUT, "slip": ROLLOUT}``.

A missing ``reasons`` is shown as none; a value of another type is shown as its text. A file that is not
JSON (:func:`slipkit.core.validation.read_json`'s one-line errors), or holds
no ``success`` anywhere, is an error naming the file and key.
"""

from __future__ import annotations

import json
import math

from slipkit.core.validation import read_json
from slipkit.core.vocabulary import STRATEGIES
from slipkit.viewer.exceptions import ViewerError

#: Keys of a rollout that are not figures to show: the verdict itself, time series, set-up.
NOT_FIGURES = frozenset({"success", "reasons", "strategy", "figures", "series", "mechanism", "contact_settings",
                         "speed", "creep", "arm"})
MAX_FIGURES = 16


def read_rollout(path: str) -> list[dict]:
    """The rollouts of ``path``: ``[{"strategy", "success", "reasons", "figures"}]``."""
    entries = _entries(read_json(path))
    if not entries:
        raise ViewerError(f"{path}: key 'success': no rollout verdict in this file "
                          f"(expected {{\"success\": true|false, \"reasons\": [...], \"figures\": {{...}}}})")
    return [_rollout(entry, name) for name, entry in entries]


def _entries(document) -> list[tuple[str | None, dict]]:
    if not isinstance(document, dict):
        return []
    if "success" in document:
        return [(None, document)]
    if isinstance(document.get("rollouts"), list):
        return [(None, e) for e in document["rollouts"] if isinstance(e, dict) and "success" in e]
    return [(k, v) for k, v in document.items() if k in STRATEGIES and isinstance(v, dict) and "success" in v]


def _rollout(entry: dict, name: str | None) -> dict:
    success = entry.get("success")
    reasons = entry.get("reasons")
    if isinstance(reasons, str):
        reasons = [reasons]
    reasons = [str(r) for r in reasons] if isinstance(reasons, list) else []
    strategy = entry.get("strategy", name)
    return {"strategy": str(strategy) if strategy is not None else None,
            "success": success if isinstance(success, bool) else None, "reasons": reasons, "figures": _figures(entry)}


def _figures(entry: dict) -> list[list[str]]:
    """``[[name, text]]``: the ``figures`` object, or the other keys; objects one level deep."""
    given = entry.get("figures")
    source = given if isinstance(given, dict) else {k: v for k, v in entry.items() if k not in NOT_FIGURES}
    # The rollout's own scalars first (grasp lost, when), then the members of its objects.
    rows = [[str(name), _text(value)] for name, value in source.items()
            if not isinstance(value, dict) and (not isinstance(value, list) or given is not None)]
    for name, value in source.items():
        if isinstance(value, dict):
            rows += [[f"{name} {key}", _text(v)] for key, v in value.items() if not isinstance(v, (dict, list))]
    return rows[:MAX_FIGURES]


def _text(value) -> str:
    if isinstance(value, bool) or value is None:
        return json.dumps(value)
    if isinstance(value, (int, float)):
        return f"{value:.4g}" if math.isfinite(value) else str(value)
    return str(value) if not isinstance(value, (dict, list)) else json.dumps(value)[:120]
