"""The demonstrator's gaze lead: scripted (a lead given as an input) or emergent (the cue is
what the current movement needs the eyes for, and the lead is what the task's timing makes it)."""

from __future__ import annotations

from functools import cache

import numpy as np
import pandas as pd
import pytest

from gazesim.agents.interaction.demonstrator import PlanExecutor, plan_step
from gazesim.agents.interaction.results import gaze_leads
from gazesim.env import parallel_env
from gazesim.scenarios import ScenarioError, apply_overrides, load_scenario
from gazesim.scenarios.schema import TaskStep
from gazesim.spaces import MotorSchema


@cache
def demonstrator_spaces():
    env = parallel_env("cup-seriation", condition="gaze", seed=0)
    spaces = env.agent_spaces("demonstrator")
    env.close()
    return spaces


def cue(lead: str, schema: MotorSchema, remaining: float) -> str | None:
    """The look cue of a place-into plan while ``schema`` runs with ``remaining`` s to go."""
    executor = PlanExecutor("demonstrator", demonstrator_spaces(), table_half=(0.35, 0.9), lead_s=0.5, lead=lead)
    plan = plan_step(TaskStep(action="place-into", object="cup1", target="cup2"), "right")
    executor.start(plan)
    executor.k = [c.schema for c in plan].index(schema)
    return executor._cue(plan[executor.k], {"status": "running", "schema": schema.value, "remaining": remaining})


@pytest.mark.parametrize("remaining", [0.05, 0.4, 1.0, 3.0])
def test_the_emergent_cue_is_the_movements_goal_whatever_the_time_left(remaining):
    assert cue("emergent", MotorSchema.REACH, remaining) == "cup1"
    assert cue("emergent", MotorSchema.GRASP, remaining) == "cup1"
    assert cue("emergent", MotorSchema.TRANSPORT, remaining) == "cup2"
    assert cue("emergent", MotorSchema.PLACE_INTO, remaining) == "cup2"
    assert cue("emergent", MotorSchema.RELEASE, remaining) == "cup2"


def test_the_scripted_cue_follows_the_hand_until_lead_s_before_it_is_due():
    assert cue("scripted", MotorSchema.TRANSPORT, 1.0) == "demonstrator.hand.right"
    assert cue("scripted", MotorSchema.TRANSPORT, 0.4) == "cup2"
    assert cue("scripted", MotorSchema.REACH, 1.0) == "demonstrator.hand.right"
    assert cue("scripted", MotorSchema.REACH, 0.4) == "cup1"


def test_an_unknown_lead_is_refused_with_its_name():
    with pytest.raises(ValueError, match="'sometimes'"):
        PlanExecutor("demonstrator", demonstrator_spaces(), table_half=(0.35, 0.9), lead_s=0.5, lead="sometimes")
    with pytest.raises(ScenarioError, match="gaze_lead"):
        apply_overrides(load_scenario("cup-seriation"), {"agents": {"demonstrator": {"gaze_lead": "sometimes"}}})


@cache
def leads(seed: int, lead: str) -> list[dict]:
    env = parallel_env("cup-seriation", condition="gaze", seed=seed, agents={"demonstrator": {"gaze_lead": lead}})
    policies = env.scripted_policies()
    observations, infos = env.reset(seed=seed)
    for name, policy in policies.items():
        policy.reset(env.policy_rng(name))
    looks = set()
    while env.agents:
        actions = {a: policies[a].act(observations[a], infos[a]) for a in env.agents}
        if env.part == 0:
            looks.add(int(actions["demonstrator"]["look"]))
        observations, _, _, _, infos = env.step(actions)
    stimuli = env.stimuli("demonstrator")
    timeline = env.record().timeline_frame()
    env.close()
    cued = {stimuli[k - 1] for k in looks if k > 0}
    if lead == "emergent":
        assert not any(".hand." in s for s in cued), cued  # the emergent cue never names a hand
    else:
        assert any(".hand." in s for s in cued), cued  # the scripted one does, while the hand travels
    return gaze_leads(timeline, "demonstrator")


@pytest.mark.parametrize("seed", [0, 1])
def test_the_emergent_lead_varies_with_the_movement_and_is_measured_from_the_timeline(seed):
    """With no time in the rule, the measured leads differ from movement to movement (the
    transport's duration, the moving hand's saliency winning now and then) instead of sitting
    at one value, as the scripted ones do (the input's 0.5 s, measured to the tick at 0.525 s)."""
    emergent = [m["lead_s"] for m in leads(seed, "emergent")]
    values = np.array([v for v in emergent if v is not None])
    assert len(emergent) == 8 and len(values) >= 6  # reach and transport of four moves, most on the goal
    assert (values >= 0).all() and np.ptp(values) >= 0.2, values
    scripted = np.array([m["lead_s"] for m in leads(seed, "scripted")], dtype=float)
    # the contrast: the input's lead, to a tick, on all moves but at most one (where the moving
    # hand hid the cued goal from the eye for a moment and broke the look)
    assert np.sum(np.abs(scripted - 0.525) <= 0.026) >= len(scripted) - 1, scripted


def test_the_lead_is_the_unbroken_look_and_the_goal_share_counts_every_tick_on_the_goal():
    phases = ["1→2: transport"] * 5 + ["1→2: place_into"]
    targets = ["demonstrator.hand.left", "cup2", "cup2", "demonstrator.hand.left", "cup2", "cup2"]
    timeline = pd.DataFrame(
        {
            "step": range(6),
            "t": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5],
            "agent": ["demonstrator"] * 6,
            "phase": phases,
            "target": targets,
        }
    )
    (move,) = gaze_leads(timeline, "demonstrator")
    assert move["goal"] == "cup2" and move["movement"] == "transport"
    assert move["lead_s"] == pytest.approx(0.1)  # since the look that began at 0.4
    assert move["goal_share"] == pytest.approx(3 / 5)  # 3 of the transport's 5 ticks on cup2
    timeline.loc[4, "target"] = "cup1"  # off the goal as the hand arrives: no lead of either kind
    (move,) = gaze_leads(timeline, "demonstrator")
    assert move["lead_s"] is None and move["goal_share"] == pytest.approx(2 / 5)
