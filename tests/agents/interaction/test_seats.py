"""Every imitator recovers the demonstration from its own seat (``crowded-table``): the
summary and the report give each one's recovered sequence, agreement and joint attention."""

from __future__ import annotations

from functools import cache

import pytest

from gazesim import env as gazesim_env
from gazesim.agents.interaction.results import sequence_agreement
from gazesim.outcome import summarise
from gazesim.runner import simulate


@cache
def crowded_summary(seed: int) -> dict:
    """crowded-table with imitator3 blind to the demonstrator's gaze (the no-gaze preset), a
    short imitation (the others only need its first tick to recover)."""
    env = gazesim_env.parallel_env(
        "crowded-table",
        seed=seed,
        timing={"imitation_s": 1.0},
        agents={"imitator3": {"gaze_signal": False, "attention": {"preset": "no-gaze"}}},
    )
    record, reports = simulate(env, seed)
    env.close()
    summary = summarise(record, reports)
    return summary


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_each_seat_recovers_from_what_it_saw(seed):
    summary = crowded_summary(seed)
    seats = summary["outcome"]["seats"]
    demonstrated = summary["outcome"]["demonstration"]["actions"]
    assert list(seats) == ["imitator", "imitator2", "imitator3", "imitator4"]
    assert [s["reproduces"] for s in seats.values()] == [True, False, False, False]
    for seat in seats.values():
        assert seat["recovered_agreement"] == pytest.approx(
            sequence_agreement(seat["recovered_sequence"], demonstrated)
        )
        assert seat["joint_attention"] == pytest.approx(
            summary["attention"]["joint_attention"][name_of(seats, seat)], abs=1e-4
        )
    following = [seats[n]["recovered_agreement"] for n in ("imitator", "imitator2", "imitator4")]
    assert max(following) == 1.0  # a seat that follows the gaze recovers all of it
    assert seats["imitator3"]["recovered_agreement"] < max(following)  # the blind seat, from its own percepts
    assert seats["imitator3"]["joint_attention"] < min(
        seats[n]["joint_attention"] for n in ("imitator", "imitator2", "imitator4")
    )


def name_of(seats: dict, seat: dict) -> str:
    return next(n for n, s in seats.items() if s is seat)
