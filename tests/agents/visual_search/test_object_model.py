"""The object model of Natale et al. (2007) (eq. 15-18): Lidstone-smoothed blob pairs, Bayes, segmentation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gazesim.agents.visual_search.object_model import ObjectModel

A, B, C, D, E = (200.0, 20, 20), (20, 200.0, 20), (20, 20, 200.0), (120.0, 120, 120), (180.0, 180, 20)
# five colours of distinct chromaticity (RGB); A's brighter and darker shades are the same prototype


SHADE = (150.0, 15, 15)  # a darker face of A: the same prototype


def trained() -> ObjectModel:
    """Four frames with central blob A, worked by hand in the tests below.

    1. A | B, A' beside it (held) | E held, not beside A | C - D background, beside each other
    2. A | B beside it (held) | C - D - E background in a row, C also beside B
    3. A | C beside it (held) | B background, beside only C
    4. A | D beside it | E beside D (no ``held``: what is not beside A is background)
    """
    m = ObjectModel(colour_tolerance=0.25, threshold=0.9)
    m.observe([A, B, SHADE, C, D, E], 0, [(0, 1), (0, 2), (3, 4), (4, 5)], held=np.array([1, 1, 1, 0, 0, 1], bool))
    m.observe([A, B, C, D, E], 0, [(0, 1), (2, 3), (3, 4), (1, 2)], held=np.array([1, 1, 0, 0, 0], bool))
    m.observe([A, C, B], 0, [(0, 1), (1, 2)], held=np.array([1, 1, 0], bool))
    m.observe([A, D, E], 0, [(0, 1), (1, 2)])
    return m


def test_lidstone_counts_by_hand():
    m = trained()
    assert m.frames == 4 and m.smoothing == 0.25  # lambda = 1 / n
    a, b, c, d, e = m.assign([A, B, C, D, E])
    # parts: B in frames 1, 2; C in 3; D in 4; A's own shade and the held E apart from A are not parts
    assert m.adjacent_counts[[a, b, c, d, e]].tolist() == [0, 2, 1, 1, 0]
    # beside a background blob: C in frames 1, 2; D in 1, 2; E in 2 (never B: beside only held C)
    assert m.apart_counts[[a, b, c, d, e]].tolist() == [0, 0, 2, 2, 1]
    # (count + lambda) / (n + 2 lambda): n + 2 lambda = 4.5
    np.testing.assert_allclose(m.p_given_object([b, c, d, e]), [2.25 / 4.5, 1.25 / 4.5, 1.25 / 4.5, 0.25 / 4.5])
    np.testing.assert_allclose(m.p_given_background([b, c, d, e]), [0.25 / 4.5, 2.25 / 4.5, 2.25 / 4.5, 1.25 / 4.5])
    np.testing.assert_allclose(m.p_given_object([-1]), [0.25 / 4.5])  # a colour never seen: lambda only
    np.testing.assert_allclose(m.central_colour, A)


def test_posterior_by_hand():
    m = trained()
    b, c, d = m.assign([B, C, D])
    assert m.posterior([b]) == pytest.approx(2.25 / 2.5)  # the B factors: 2.25 against 0.25
    assert m.posterior([b, d]) == pytest.approx(2.25 * 1.25 / (2.25 * 1.25 + 0.25 * 2.25))  # 5/6
    assert m.posterior([c]) == pytest.approx(1.25 / 3.5)
    assert m.posterior([b, b]) == m.posterior([b])  # one measurement per prototype
    assert m.posterior([b, -1]) == pytest.approx(m.posterior([b]))  # unknown colours say nothing
    assert m.posterior([]) == 0.5  # P(O) = P(~O)


def test_the_central_colour_is_not_a_part_of_itself():
    m = ObjectModel()
    for _ in range(3):  # a two-faced block of B_c's colour: its other face is beside the central one
        m.observe([A, SHADE], 0, [(0, 1)])
    assert m.parts_per_frame == 0.0 and np.isnan(m.background_similarity())
    hit = m.match([A, SHADE], 0, [False, True])
    assert hit.probability == 0.5 and not hit.detected and hit.prototypes == ()


def test_background_similarity_by_hand():
    m = trained()
    b, c, d = m.assign([B, C, D])
    p, q = m.p_given_object([b, c, d]), m.p_given_background([b, c, d])
    expected = np.mean(np.sqrt(p * q) + np.sqrt((1 - p) * (1 - q)))
    assert m.background_similarity() == pytest.approx(expected)
    assert m.parts_per_frame == 1.0


def test_colour_feature_ignores_shading_but_not_darkness():
    from gazesim.agents.visual_search.object_model import colour_feature

    red, shaded = np.array([220.0, 40.0, 40.0]), np.array([140.0, 25.0, 25.0])
    table, khaki = np.array([158.0, 122.0, 84.0]), np.array([179.0, 168.0, 143.0])
    wheel, floor = np.array([20.0, 20.0, 26.0]), np.array([115.0, 115.0, 115.0])
    f = colour_feature(np.array([red, shaded, table, khaki, wheel, floor]))
    d = lambda i, j: np.linalg.norm(f[i] - f[j])  # noqa: E731
    assert d(0, 1) < 0.25 < min(d(2, 3), d(3, 5), d(4, 5))
    m = ObjectModel()
    m.observe([red, shaded, table, khaki, wheel, floor], 0, [(0, 1), (0, 2), (0, 3)])
    assert m.assign([red, shaded]).tolist() == [0, 0] and len(set(m.assign([table, khaki, wheel, floor]).tolist())) == 4


def test_frames_fixating_another_part_are_left_out():
    m = trained()
    before = m.posterior(m.assign([B]))
    m.observe([C, B, A], 0, [(0, 1), (0, 2)])  # the eye slipped to C: not a frame of B_c = A
    np.testing.assert_allclose(m.central_colour, A)
    assert m.frames == 4 and m.posterior(m.assign([B])) == pytest.approx(before)
    for _ in range(5):  # until C is central more often than A
        m.observe([C, D], 0, [(0, 1)])
    np.testing.assert_allclose(m.central_colour, C)
    assert m.frames == 6


def test_detection_and_figure_ground_segmentation():
    m = trained()
    b, d = m.assign([B, D])
    # fixating A with B and D around it, an unknown colour too, C far away
    unknown = (20.0, 200, 200)
    hit = m.match([A, B, D, unknown, C], 0, [False, True, True, True, False])
    assert hit.central_matches and hit.probability == pytest.approx(5 / 6) == pytest.approx(m.posterior([b, d]))
    assert not hit.detected  # 5/6 is under this model's threshold, 0.9
    assert hit.prototypes == (-1, b, d)
    assert hit.figure.tolist() == [True, False, False, False, False]  # eq. 18: P(B|O) = 0.5 is not > 0.5
    # the background colour C next to A: not the object
    miss = m.match([A, C], 0, [False, True])
    assert miss.probability == pytest.approx(m.posterior(m.assign([C]))) and not miss.detected
    # the object's colours around another central blob: not the pairs the model knows
    other = m.match([C, B, D], 0, [False, True, True])
    assert not other.central_matches and other.probability == 0.0 and not other.detected
    # invalid (too large or too small) blobs are not measurements
    masked = m.match([A, B, C], 0, [False, True, True], valid=np.array([True, True, False]))
    assert masked.probability == pytest.approx(m.posterior([b]))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 4), st.integers(0, 4)), min_size=1, max_size=25), st.data())
def test_posterior_is_a_probability_and_grows_with_object_evidence(frames, data):
    m = ObjectModel(colour_tolerance=0.2)
    palette = [A, B, C, D, E]
    for near, far in frames:
        colours = [A, palette[near], palette[far], palette[(far + 1) % 5]]
        m.observe(colours, 0, [(0, 1), (2, 3)], valid=np.array([True, near != 0, far != 0, far != 4]))
    known = m.assign(palette[1:])
    known = known[known >= 0]
    if not known.size:
        return
    chosen = data.draw(st.lists(st.sampled_from(list(known)), max_size=4))
    p = m.posterior(chosen)
    assert 0.0 < p < 1.0
    ratio = m.p_given_object(known) / m.p_given_background(known)
    best = int(known[np.argmax(ratio)])
    if ratio.max() > 1 and best not in chosen:
        assert m.posterior(chosen + [best]) > p


@pytest.mark.parametrize(
    "call, match",
    [
        pytest.param(lambda: ObjectModel(threshold=1.0), "threshold", id="threshold"),
        pytest.param(lambda: ObjectModel(colour_tolerance=0), "colour_tolerance", id="tolerance"),
        pytest.param(lambda: ObjectModel().observe([A], 2, []), "central", id="central"),
        pytest.param(lambda: ObjectModel().observe([A, B], 0, [(0, 2)]), "pairs", id="pairs"),
        pytest.param(lambda: ObjectModel().observe([A, B], 0, [(0, 1)], held=[True]), "held", id="held"),
        pytest.param(lambda: ObjectModel().observe([(1.0, 2.0)], 0, []), "colours", id="colours"),
        pytest.param(lambda: ObjectModel().match([A], 0, [False]), "no training", id="untrained"),
    ],
)
def test_bad_arguments_are_named(call, match):
    with pytest.raises(ValueError, match=match):
        call()
