"""Which room properties predict success: read back from room ids, ranked against outcomes."""

from __future__ import annotations

import json

import pytest

from privnav.evaluation.room_factors import failure_factors, room_properties


def test_room_factors_find_the_property_the_outcomes_follow(tmp_path):
    rooms = list(range(2000000, 2000016))
    contrast = {r: room_properties(r)["edge_tape_contrast"] for r in rooms}
    median = sorted(contrast.values())[len(rooms) // 2]
    attempts = [{"room": r, "success": contrast[r] >= median} for r in rooms for _ in range(2)]
    suite = {"conditions": [{"name": "test rooms", "attempts": attempts}]}
    (tmp_path / "suite.json").write_text(json.dumps(suite))
    result = failure_factors([tmp_path / "suite.json"], permutations=500)
    top = result["factors"][0]
    assert top["property"] == "edge_tape_contrast" and top["rho"] > 0.8 and top["p"] < 0.01
    assert top["mean_failing_rooms"] < top["mean_lapping_rooms"]
    assert len(result["rooms"]) == 16
    suite["conditions"][0]["attempts"] = attempts[:4]  # two rooms only
    (tmp_path / "few.json").write_text(json.dumps(suite))
    with pytest.raises(ValueError, match=">= 3 rooms"):
        failure_factors([tmp_path / "few.json"])
