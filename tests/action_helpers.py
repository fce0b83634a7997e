"""A small agent's spaces and a strategy of raw actions within them, shared by the action
codec's tests."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from gazesim.spaces import SCHEMAS, build_spaces

STIMULI = ("cup1", "cup2", "block-red", "demonstrator.hand.left", "demonstrator.hand.right", "demonstrator")
OBJECTS = ("cup1", "cup2", "block-red")
SPACES = build_spaces(STIMULI, OBJECTS, n_joints=10, n_steps=4)
HALF = (0.35, 0.5)
unit = st.floats(-1.0, 1.0, width=32, allow_nan=False)


@st.composite
def raw_actions(draw):
    return {
        "look": draw(st.integers(0, len(STIMULI))),
        "schema": draw(st.integers(0, len(SCHEMAS) - 1)),
        "target": draw(st.integers(0, len(OBJECTS))),
        "hand": draw(st.integers(0, 1)),
        "point": np.array([draw(unit), draw(unit)], np.float32),
        "say": draw(st.integers(0, len(OBJECTS))),
        "finish": draw(st.integers(0, 1)),
    }
