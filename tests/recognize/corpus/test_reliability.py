"""Tests of recognize.corpus.reliability: bins and flag counts counted by hand,
and the diagram is a PNG."""

from recognize.corpus.reliability import reliability, reliability_png


def _row(probability, miss, ambiguous, base_ok=True):
    return {"probability": probability, "miss": miss, "ambiguous": ambiguous, "base_ok": base_ok}


def test_bins_and_flags_counted_by_hand():
    rows = [_row(0.995, False, False), _row(0.999, False, False), _row(0.999, True, False),
            _row(0.6, True, True), _row(0.65, False, True), _row(0.3, True, True),
            _row(0.9, False, False, base_ok=None)]  # unlabelled: not scored
    table = reliability(rows)
    bins = {(b["low"], b["high"]): b for b in table["bins"]}
    assert bins[(0.99, 1.0)]["n"] == 3 and abs(bins[(0.99, 1.0)]["observed"] - 2 / 3) < 1e-12
    assert abs(bins[(0.99, 1.0)]["predicted"] - (0.995 + 0.999 + 0.999) / 3) < 1e-12
    assert bins[(0.5, 0.7)]["n"] == 2 and bins[(0.5, 0.7)]["observed"] == 0.5
    assert bins[(0.0, 0.5)]["n"] == 1 and bins[(0.0, 0.5)]["observed"] == 0.0
    assert (table["right"], table["right_flagged"], table["wrong"], table["wrong_unflagged"]) == (3, 1, 3, 1)


def test_the_diagram_is_a_png():
    picture = reliability_png(reliability([_row(0.97, False, False), _row(0.6, True, True)]))
    assert picture[:8] == b"\x89PNG\r\n\x1a\n" and len(picture) > 1000
