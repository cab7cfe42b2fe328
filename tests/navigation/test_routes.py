from __future__ import annotations

import pytest

from privnav.routes import paired


def _row(room: int, pair: int, success: bool, goal: str = "desk") -> dict[str, object]:
    return {"room": room, "pair": pair, "success": success, "start": ["loop-a", 1.0], "goal": goal}


def test_paired_counts_the_routes_won_and_lost_and_centres_the_difference() -> None:
    new = [_row(1, 0, True), _row(1, 1, True), _row(2, 0, True), _row(2, 1, False)]
    old = [
        _row(1, 0, False),
        _row(1, 1, True),
        _row(2, 0, True),
        _row(2, 1, True),
        _row(3, 0, True),
    ]
    result = paired(new, old)
    assert (result["routes"], result["rooms"]) == (4, 2)  # room 3 is in one set only
    assert (result["new_successes"], result["old_successes"]) == (3, 3)
    assert result["won"] == [[1, 0]] and result["lost"] == [[2, 1]]
    ci = result["difference"]
    assert ci["estimate"] == 0.0 and ci["low"] < 0.0 < ci["high"]


def test_paired_refuses_routes_that_are_not_the_same() -> None:
    with pytest.raises(ValueError, match="room 1 pair 0 is not the same route"):
        paired([_row(1, 0, True)], [_row(1, 0, True, goal="table")])
    with pytest.raises(ValueError, match="share no"):
        paired([_row(1, 0, True)], [_row(2, 0, True)])
