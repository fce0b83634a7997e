"""Where the object model is matched during the search (Natale et al. 2007: "after the saccade the
model of the object is matched against the blob that is being fixated and its surrounding"), and
the per-fixation traces table."""

import numpy as np
import pyarrow.parquet as pq

from gazesim.agents.visual_search.exploration import object_measurements
from gazesim.agents.visual_search.object_model import ObjectModel
from gazesim.agents.visual_search.search import _corrective, _match_here
from gazesim.agents.visual_search.traces import TRACE_FILE, TRACE_SCHEMA, trace_table, write_traces
from gazesim.attention.image import ImagePipeline, blob_adjacency

TABLE, RED, CYAN, GREEN, YELLOW = (158, 122, 84), (200, 20, 20), (40, 160, 200), (30, 160, 40), (220, 200, 20)


def _image(toy_at: tuple[int, int]) -> np.ndarray:
    """A table with a two-part toy (red body, cyan cabin beside it) and two blocks side by side."""
    img = np.zeros((128, 128, 3), np.uint8)
    img[:] = TABLE
    r, c = toy_at
    img[r : r + 20, c : c + 20] = RED
    img[r : r + 20, c + 20 : c + 34] = CYAN
    img[100:118, 8:26] = GREEN
    img[100:118, 26:44] = YELLOW
    return img


def _blobs(img: np.ndarray):
    pipe = ImagePipeline(img.shape[:2])
    return pipe.process(img).blobs


def _trained() -> ObjectModel:
    """Three frames of the toy with its red body at the fovea; the blocks are the background."""
    model = ObjectModel()
    for _ in range(3):
        blobs = _blobs(_image((54, 54)))
        centre = blobs.central()
        ok = object_measurements(blobs, model.colour_tolerance, None)
        held = np.linalg.norm(blobs.mean_rgb - np.array(GREEN), axis=1) > 40
        held &= np.linalg.norm(blobs.mean_rgb - np.array(YELLOW), axis=1) > 40
        model.observe(blobs.mean_rgb, centre, blob_adjacency(blobs.labels), valid=ok, held=held)
    return model


def test_the_toy_at_the_fovea_is_detected():
    model = _trained()
    assert model.frames == 3 and model.parts_per_frame >= 1
    match, row = _match_here(model, _blobs(_image((54, 54))))
    assert match.central_matches and match.detected and match.probability > 0.9


def test_the_toy_in_the_periphery_is_not_matched_without_a_saccade():
    """The fovea on the table, the toy beside it: no match (the table touches everything)."""
    model = _trained()
    blobs = _blobs(_image((10, 80)))
    match, row = _match_here(model, blobs)
    assert row == blobs.central() and not match.central_matches
    assert match.probability == 0.0 and not match.detected
    # nor is a corrective saccade offered from the table to a blob that far from the fovea
    assert not _corrective(model, blobs, blobs.central(), None, 128).any()


def test_a_fixation_on_the_cabin_offers_a_corrective_saccade_to_the_body():
    model = _trained()
    blobs = _blobs(_image((54, 36)))  # the cabin (columns 56-70) at the fovea, the body beside it
    centre = blobs.central()
    assert np.linalg.norm(blobs.mean_rgb[centre] - np.array(CYAN)) < 40
    match, _ = _match_here(model, blobs)
    assert not match.central_matches and not match.detected
    beside = _corrective(model, blobs, centre, None, 128)
    assert beside.sum() == 1 and np.linalg.norm(blobs.mean_rgb[beside][0] - np.array(RED)) < 40


SESSIONS = [
    {
        "session": 0,
        "target": "toy-car",
        "searches": [
            [
                dict(
                    saccade=1,
                    fixated="block-red",
                    blob_of="block-red",
                    central=True,
                    parts=0,
                    probability=0.5,
                    detected=False,
                    saliency=0.8,
                ),
                dict(
                    saccade=2,
                    fixated="toy-car",
                    blob_of="toy-car",
                    central=True,
                    parts=3,
                    probability=0.99,
                    detected=True,
                    saliency=0.7,
                ),
            ]
        ],
    },
    {"session": 1, "target": "toy-airplane", "searches": []},
]


def test_the_traces_table_has_one_row_per_fixation_and_the_schema(tmp_path):
    table = trace_table(SESSIONS)
    assert table.schema == TRACE_SCHEMA and table.num_rows == 2
    assert table.column("saccade").to_pylist() == [1, 2] and table.column("trial").to_pylist() == [1, 1]
    path = write_traces(tmp_path, SESSIONS)
    assert path == tmp_path / TRACE_FILE and sorted(p.name for p in tmp_path.iterdir()) == [TRACE_FILE]
    back = pq.read_table(path)
    assert back.schema.equals(TRACE_SCHEMA) and back.equals(table)


def test_the_task_writes_the_traces_into_a_run_folder(tmp_path):
    from types import SimpleNamespace

    from gazesim.agents.visual_search.task import VisualSearchTask

    record = SimpleNamespace(task={"sessions": SESSIONS})
    (path,) = VisualSearchTask.write_run_files(None, tmp_path, record)  # type: ignore[arg-type]
    assert path.name == TRACE_FILE and pq.read_table(path).num_rows == 2


def test_a_fixated_place_stays_inhibited_while_the_blob_there_shows_its_colour():
    """The IOR (Natale et al. 2007): a toy's red body recorded at a place stays inhibited when, from
    the next viewpoint, the blob nearest that place is the toy's cyan cabin; a blob of another
    colour there, or the same red elsewhere, is not inhibited."""
    from gazesim.agents.visual_search.search import IOR_PLACE, _inhibited
    from gazesim.attention.image import BlobIOR

    ior = BlobIOR(5, colour_tolerance=80.0, position_tolerance=IOR_PLACE)
    ior.record(np.array(RED, float), np.array([0.10, 0.00, 0.60]))
    colours = np.array([CYAN, RED, GREEN, RED], float)
    places = np.array([[0.10, 0.005, 0.60], [0.12, 0.02, 0.60], [0.11, -0.01, 0.60], [0.40, 0.00, 0.60]])
    for _ in range(3):  # seen again and again: the record is never released by the cabin beside it
        assert _inhibited(ior, colours, places).tolist() == [False, True, False, False]
    assert len(ior.list.positions) == 1
    for k in range(5):  # five newer fixations push it out (first in, first out)
        ior.record(np.array(GREEN, float), np.array([-0.3 + 0.1 * k, 0.2, 0.60]))
    assert not _inhibited(ior, colours, places)[1]
