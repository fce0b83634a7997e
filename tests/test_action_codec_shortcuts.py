"""The shortcuts of the action codec and the interaction policies give what the long way gives:
decode_action's shared pointless actions, encode_command, demonstrator.action's idle mapping,
and the humanoid's float32 readers."""

from __future__ import annotations

import numpy as np
from action_helpers import HALF, OBJECTS, SPACES, STIMULI, raw_actions
from hypothesis import given, settings

from gazesim.agents.interaction.demonstrator import action
from gazesim.spaces import (
    SCHEMAS,
    AgentAction,
    Command,
    MotorSchema,
    build_spaces,
    decode_action,
    encode_action,
    encode_command,
)


def _decoded_afresh(raw):
    """decode_action's reading, made without its shared actions."""
    schema = SCHEMAS[raw["schema"]]
    target = OBJECTS[raw["target"] - 1] if raw["target"] > 0 else None
    point = None
    if schema in (MotorSchema.PUSH, MotorSchema.HIT):
        point = (float(raw["point"][0]), float(raw["point"][1]))
    elif target is None and schema in (MotorSchema.TRANSPORT, MotorSchema.PLACE_INTO):
        point = (float(raw["point"][0]) * HALF[0], float(raw["point"][1]) * HALF[1])
    return AgentAction(
        Command(schema, target, ("left", "right")[raw["hand"]], point),
        look=STIMULI[raw["look"] - 1] if raw["look"] > 0 else None,
        say=OBJECTS[raw["say"] - 1] if raw["say"] > 0 else None,
        finish=bool(raw["finish"]),
    )


@settings(max_examples=300, deadline=None)
@given(raw_actions())
def test_decode_twice_gives_the_action_made_afresh(raw):
    first = decode_action(SPACES, raw, table_half=HALF)
    again = decode_action(SPACES, dict(raw), table_half=HALF)
    assert first == again == _decoded_afresh(raw)


def test_shared_actions_are_kept_per_spaces():
    other = build_spaces(("cup2", "cup1"), ("cup2", "cup1"), n_joints=10, n_steps=4)
    raw = {"schema": SCHEMAS.index(MotorSchema.REACH), "target": 1, "look": 1}
    assert decode_action(SPACES, raw, table_half=HALF).command.target == "cup1"
    assert decode_action(other, raw, table_half=HALF).command.target == "cup2"
    assert decode_action(other, raw, table_half=HALF).look == "cup2"


def _same_mapping(a, b):
    assert list(a) == list(b)
    for key in a:
        if isinstance(a[key], np.ndarray):
            assert a[key].dtype == b[key].dtype and a[key].tobytes() == b[key].tobytes(), key
        else:
            assert type(a[key]) is type(b[key]) and a[key] == b[key], key


@settings(max_examples=300, deadline=None)
@given(raw_actions())
def test_encode_command_is_encode_action_of_its_parts(raw):
    decoded = decode_action(SPACES, raw, table_half=HALF)
    _same_mapping(
        encode_command(
            SPACES, decoded.command, look=decoded.look, say=decoded.say, finish=decoded.finish, table_half=HALF
        ),
        encode_action(SPACES, decoded, table_half=HALF),
    )


def test_the_idle_action_is_encode_action_of_the_idle_command():
    for finish in (False, True):
        _same_mapping(
            action(SPACES, finish=finish, table_half=HALF),
            encode_action(SPACES, AgentAction(Command(), finish=finish), table_half=HALF),
        )


def test_the_idle_actions_do_not_share_their_point():
    first, second = action(SPACES, table_half=HALF), action(SPACES, table_half=HALF)
    first["point"][0] = 1.0
    assert second["point"][0] == 0.0


def test_float32_readers_round_the_float64_values():
    from gazesim.env import parallel_env

    env = parallel_env("cup-seriation", condition="gaze", seed=0)
    try:
        env.reset(seed=0)
        for _ in range(5):
            env.step({a: env.noop_action(a) for a in env.agents})
        for name in env.possible_agents:
            humanoid = env.world.humanoid(name)
            for read in (humanoid.joint_state, humanoid.hand_positions):
                wide, narrow = read(), read(np.float32)
                assert narrow.dtype == np.float32 and narrow.tobytes() == wide.astype(np.float32).tobytes()
    finally:
        env.close()
