"""Reading the result ``slipkit plan`` and ``slipkit compare`` plan: one checked
:class:`~slipkit.core.result.Result` from a file, and the warning line when its
recognition says it is ambiguous."""

from __future__ import annotations

import json


def read_result(path: str):
    """The one result in ``path`` (a JSON object, or JSON Lines with one result),
    checked, as a :class:`~slipkit.core.result.Result`."""
    from execute.exceptions import ExecuteError
    from slipkit.core.inputs import read_text
    from slipkit.core.result import Result

    text = read_text(path, "result", ExecuteError)
    try:
        result = json.loads(text)
    except json.JSONDecodeError as error:
        lines = [line for line in text.splitlines() if line.strip()]
        if len(lines) > 1:
            raise ExecuteError(f"{path}: holds {len(lines)} JSON lines; plan one result at a "
                               "time", file=path) from None
        raise ExecuteError(f"{path}: not valid JSON: line {error.lineno}: {error.msg}", file=path) from None
    except RecursionError:
        raise ExecuteError(f"{path}: not usable JSON: nested too deeply", file=path) from None
    if not isinstance(result, dict):
        raise ExecuteError(f"{path}: not a JSON object", file=path)
    if "error" in result:
        raise ExecuteError(f"{path}: the recognition failed: {result['error']}", file=path)
    return Result.from_dict(result, path)


def ambiguity_warning(result, path: str) -> str | None:
    """One line when the result (a Result) says its recognition is ambiguous
    (``confidence``), else None."""
    confidence = result.confidence
    if not isinstance(confidence, dict) or confidence.get("ambiguous") is not True:
        return None
    settings = result.settings if isinstance(result.settings, dict) else {}
    stated = settings.get("ambiguous_probability", 0.1)
    parts = []
    for kind in ("base", "interaction"):
        runner_up, margin = confidence.get(f"{kind}_runner_up"), confidence.get(f"{kind}_margin")
        risk = confidence.get(f"{kind}_runner_up_probability")
        if runner_up is None or not isinstance(margin, (int, float)):
            continue
        if isinstance(risk, (int, float)):
            if risk > stated:
                parts.append(f"{kind} {getattr(result, kind)} over {runner_up}: runner-up probability {risk:.2f}")
        elif margin < 0.3:  # a result written before confidence had probabilities: its margins' old rule
            parts.append(f"{kind} {getattr(result, kind)} over {runner_up} by a factor {10 ** margin:.2g}")
    if confidence.get("tie"):
        parts.append("decided by a tie")
    return (f"slipkit plan: warning: {path}: the recognition is ambiguous ({'; '.join(parts)}): "
            "planning it anyway; check the recording, give --strategy, or plan the runner-up with "
            "--model runner-up")
