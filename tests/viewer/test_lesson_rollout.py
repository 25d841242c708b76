"""A rollout file (``slipkit rollout``'s JSON) is read defensively: the shapes it may take,
values of other types shown as text, and a one-line error naming file and key otherwise."""

from __future__ import annotations

import json

import pytest

from slipkit.core.errors import SlipkitError
from slipkit.viewer.lesson import read_rollout


def write(tmp_path, document, name="rollout.json") -> str:
    path = tmp_path / name
    path.write_text(document if isinstance(document, str) else json.dumps(document))
    return str(path)


def test_one_rollout_with_its_verdict_reasons_and_figures(tmp_path):
    path = write(tmp_path, {"strategy": "slip", "success": True, "reasons": "held and turned",
                            "figures": {"handle_turn_deg": 64.21234, "ok": True, "where": [1, 2]}, "extra": 1})
    assert read_rollout(path) == [{"strategy": "slip", "success": True, "reasons": ["held and turned"],
                                   "figures": [["handle_turn_deg", "64.21"], ["ok", "true"], ["where", "[1, 2]"]]}]


def test_figures_beside_the_verdict_as_slipkit_rollout_writes_them(tmp_path):
    path = write(tmp_path, {"success": False, "reasons": ["the grasp was lost at t = 3.10 s"], "strategy": "slip",
                            "mode": "hand", "grasp_lost": True, "turn_in_hand_deg": {"error_max": 2.5, "unit": "deg"},
                            "series": {"t": [0, 1]}, "mechanism": {"kind": "door"}, "samples": [1, 2]})
    rollout = read_rollout(path)[0]
    assert rollout["success"] is False and rollout["strategy"] == "slip"
    assert rollout["figures"] == [["mode", "hand"], ["grasp_lost", "true"], ["turn_in_hand_deg error_max", "2.5"],
                                  ["turn_in_hand_deg unit", "deg"]]


@pytest.mark.parametrize("document", [
    {"rollouts": [{"strategy": "rigid", "success": False}, {"strategy": "slip", "success": True}, {"no": 1}]},
    {"rigid": {"success": False}, "slip": {"success": True}, "meta": {"success": True}},
])
def test_several_rollouts_each_placed_by_strategy(tmp_path, document):
    rollouts = read_rollout(write(tmp_path, document))
    assert [(r["strategy"], r["success"]) for r in rollouts] == [("rigid", False), ("slip", True)]
    assert all(r["reasons"] == [] and r["figures"] == [] for r in rollouts)


def test_a_verdict_that_is_not_a_bool_is_shown_as_none(tmp_path):
    assert read_rollout(write(tmp_path, {"success": "yes", "reasons": 5}))[0] == {
        "strategy": None, "success": None, "reasons": [], "figures": []}


@pytest.mark.parametrize("document, message", [
    ("{not json", "not JSON"),
    ([1, 2], "expected a JSON object"),
    ({"figures": {}}, "key 'success'"),
])
def test_a_file_without_a_verdict_is_one_line_naming_it(tmp_path, document, message):
    path = write(tmp_path, document)
    with pytest.raises(SlipkitError) as raised:
        read_rollout(path)
    assert path in str(raised.value) and message in str(raised.value) and "\n" not in str(raised.value)
