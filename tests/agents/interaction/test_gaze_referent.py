"""What the partner's gaze point refers to: the nearest stimulus, or the stack holding it
(``gaze_referent: stack``, :func:`gazesim.agents.interaction.looking.stack_of`)."""

from __future__ import annotations

import numpy as np

from gazesim.agents.interaction.looking import stack_of
from gazesim.attention import Stimuli

OBJECT, HAND = 0, 1


def scene(positions, sizes, kinds, visible=None) -> Stimuli:
    n = len(positions)
    return Stimuli(
        ids=tuple(f"s{i}" for i in range(n)),
        kinds=np.asarray(kinds),
        positions=np.asarray(positions, float),
        velocities=np.zeros((n, 3)),
        colours=np.full((n, 3), 0.5),
        context_colours=np.full((n, 6, 3), 0.2),
        sizes=np.asarray(sizes, float),
        visible=np.ones(n, bool) if visible is None else np.asarray(visible, bool),
    )


# cups 0 < 1 < 2 nested at x = 0 (each centre a little higher), cup 3 alone 0.3 m away, a hand
# above the stack; sizes are diameters, so a rim encloses what lies within half of it
NESTED = dict(
    positions=[(0.0, 0.0, 0.80), (0.01, 0.0, 0.81), (0.0, 0.01, 0.82), (0.3, 0.0, 0.80), (0.0, 0.0, 0.95)],
    sizes=[0.06, 0.08, 0.10, 0.12, 0.05],
    kinds=[OBJECT, OBJECT, OBJECT, OBJECT, HAND],
)


def test_a_look_at_an_inner_cup_refers_to_the_outer_cup_of_its_stack():
    s = scene(**NESTED)
    assert stack_of(0, s) == 2 and stack_of(1, s) == 2 and stack_of(2, s) == 2


def test_a_cup_alone_and_a_hand_refer_to_themselves():
    s = scene(**NESTED)
    assert stack_of(3, s) == 3  # cup 3 is larger than the stack but 0.3 m from it
    assert stack_of(4, s) == 4  # a hand above the stack is not in it


def test_an_outer_cup_out_of_sight_does_not_claim_the_look():
    s = scene(**NESTED, visible=[True, True, False, True, True])
    assert stack_of(0, s) == 1


def test_the_stack_is_followed_rim_by_rim():
    # cup 0 lies within cup 1's rim but not within cup 2's; cup 1 lies within cup 2's
    s = scene(
        positions=[(0.035, 0.0, 0.8), (0.02, 0.0, 0.8), (0.0, 0.0, 0.8)],
        sizes=[0.02, 0.05, 0.06],
        kinds=[OBJECT, OBJECT, OBJECT],
    )
    assert stack_of(0, s) == 2
