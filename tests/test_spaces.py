"""The action codec of spaces.py: encode and decode are inverse on everything a policy can
say, and check_action refuses what does not fit before the env reads it."""

from __future__ import annotations

import numpy as np
import pytest
from action_helpers import HALF, OBJECTS, SPACES, STIMULI, raw_actions
from hypothesis import given, settings
from hypothesis import strategies as st

from gazesim.spaces import (
    MIN_DIRECTION,
    SCHEMAS,
    ActionError,
    AgentAction,
    Command,
    MotorSchema,
    check_action,
    decode_action,
    encode_action,
    noop_action,
)


def _meaningful_point(raw):
    schema = SCHEMAS[raw["schema"]]
    if schema in (MotorSchema.PUSH, MotorSchema.HIT):
        return np.hypot(*raw["point"].astype(float)) > MIN_DIRECTION
    return raw["target"] == 0 and schema in (MotorSchema.TRANSPORT, MotorSchema.PLACE_INTO)


@settings(max_examples=300, deadline=None)
@given(raw_actions())
def test_decode_then_encode_gives_back_the_action(raw):
    check_action("imitator", SPACES.action, raw)
    again = encode_action(SPACES, decode_action(SPACES, raw, table_half=HALF), table_half=HALF)
    for key in ("look", "schema", "target", "hand", "say", "finish"):
        assert again[key] == raw[key], key
    if SCHEMAS[raw["schema"]] in (MotorSchema.PUSH, MotorSchema.HIT) and _meaningful_point(raw):
        # a direction comes back scaled so that its larger component is ±1: same direction
        d, e = raw["point"].astype(float), again["point"].astype(float)
        assert abs(d[0] * e[1] - d[1] * e[0]) < 1e-5 and d @ e > 0 and np.isclose(np.abs(e).max(), 1)
    elif _meaningful_point(raw):
        assert np.allclose(again["point"], raw["point"], atol=1e-6)
    else:
        assert np.all(again["point"] == 0)  # no point is read: none is sent back


@settings(max_examples=200, deadline=None)
@given(
    st.sampled_from([s for s in MotorSchema if s not in (MotorSchema.PUSH, MotorSchema.HIT)]),
    st.sampled_from((None, *OBJECTS)),
    st.sampled_from(("left", "right")),
    st.tuples(st.floats(-0.35, 0.35), st.floats(-0.5, 0.5)),
    st.sampled_from((None, *STIMULI)),
    st.sampled_from((None, *OBJECTS)),
    st.booleans(),
)
def test_encode_then_decode_gives_back_the_command(schema, target, hand, xy, look, say, finish):
    wants_point = target is None and schema in (MotorSchema.TRANSPORT, MotorSchema.PLACE_INTO)
    action = AgentAction(Command(schema, target, hand, xy if wants_point else None), look, say, finish)
    raw = encode_action(SPACES, action, table_half=HALF)
    assert SPACES.action.contains({**raw, "point": raw["point"]})
    back = decode_action(SPACES, raw, table_half=HALF)
    assert (back.look, back.say, back.finish) == (look, say, finish)
    assert (back.command.schema, back.command.target, back.command.hand) == (schema, target, hand)
    if wants_point:
        assert np.allclose(back.command.point, xy, atol=1e-6)
    else:
        assert back.command.point is None


def test_the_noop_action_decodes_to_nothing_new():
    action = decode_action(SPACES, noop_action(), table_half=HALF)
    assert action == AgentAction()
    assert decode_action(SPACES, {}, table_half=HALF) == AgentAction()  # keys left out: the no-op's


@pytest.mark.parametrize(
    ("raw", "message"),
    [
        pytest.param({"look": 999}, r"'imitator': action 'look'=999 is outside 0\.\.6", id="index-too-large"),
        pytest.param({"schema": -1}, r"'schema'=-1 is outside 0\.\.7", id="negative-index"),
        pytest.param({"hand": 1.0}, r"'hand'=1\.0 is not an integer", id="float-index"),
        pytest.param({"finish": True}, r"'finish'=True is not an integer", id="bool-index"),
        pytest.param({"point": [np.nan, 0.0]}, r"'point'=\[nan, 0\.0\] is not finite", id="nan-point"),
        pytest.param({"point": [2.0, 0.0]}, r"'point'=\[2\.0, 0\.0\] is outside \[-1\.0, 1\.0\]", id="point-off-table"),
        pytest.param({"point": [0.0]}, r"has shape \(1,\), expected \(2,\)", id="point-shape"),
        pytest.param({"lok": 1}, r"unknown action key 'lok'", id="misspelt-key"),
        pytest.param(3, r"an action must be a mapping", id="not-a-mapping"),
    ],
)
def test_check_action_names_agent_key_value_and_space(raw, message):
    with pytest.raises(ActionError, match=message):
        check_action("imitator", SPACES.action, raw)
