"""gazesim.attention: object-level saliency, ordering constraints, WTA and inhibition of return.

The attention model of the attention-framework paper (n.d.) (section 3) with the object-based IOR of Natale et al.
(2007): contrast units (eq. 1-3), the saliency unit (eq. 4), winner-take-all (eq. 5), the inhibitory unit
(eq. 6), and the weights solved from the five ordering constraints of section 3.2; seed
Banjanovic-Mehmedovic et al.'s (2012) CMUcam colour tracking (``track_colour``) for the ball-approach robot; and the
image pipeline of Natale et al. (2007) for camera-based robots (:mod:`gazesim.attention.image`: log-polar retina,
opponent channels, edges, watershed proto-objects, blob saliency, blob IOR). numpy
and scipy, with numba compiling the attention step's bottom-up units, its winner and its IOR check; imports nothing else from gazesim. See ``docs/attention.md``.
"""

from gazesim.attention import image
from gazesim.attention.colour_tracking import CMUCAM1_FRAME, ColourTrack, track_colour
from gazesim.attention.config import (
    PRESETS,
    AttentionConfig,
    ConstraintGains,
    FeatureGains,
    PresetName,
    SceneRanges,
)
from gazesim.attention.features import (
    FEATURES,
    SPEED_SCALE,
    colour_contrast,
    feature_matrix,
    motion_contrast,
    sigmoid,
    skin_flag,
    target_colour_distance,
)
from gazesim.attention.image import (
    BlobFrame,
    BlobIOR,
    Blobs,
    ImagePipeline,
    LogPolarMap,
    PipelineConfig,
    blob_adjacency,
    bottom_up_saliency,
    cartesian_to_logpolar,
    edge_map,
    logpolar_map,
    logpolar_to_cartesian,
    next_saccade,
    opponent_channels,
    opponent_colour,
    to_cartesian,
    to_logpolar,
    top_down_saliency,
    total_saliency,
    watershed_blobs,
)
from gazesim.attention.inhibition import (
    ObjectIOR,
    inhibition_decay,
    inhibition_rise,
    shunt_time,
    update_inhibition,
)
from gazesim.attention.ranges import FeatureRanges
from gazesim.attention.saliency import saliency
from gazesim.attention.selection import winner_take_all
from gazesim.attention.stimuli import CONTEXT_POINTS, Stimuli, StimulusKind, TopDown
from gazesim.attention.system import AttentionSystem, Fixation
from gazesim.attention.weights import CONSTRAINTS, ConstraintConflict, Weights, constraint_rows, solve_weights

__all__ = [
    "AttentionConfig",
    "AttentionSystem",
    "CMUCAM1_FRAME",
    "CONSTRAINTS",
    "CONTEXT_POINTS",
    "ColourTrack",
    "ConstraintConflict",
    "ConstraintGains",
    "FEATURES",
    "FeatureGains",
    "FeatureRanges",
    "Fixation",
    "ObjectIOR",
    "PRESETS",
    "PresetName",
    "SPEED_SCALE",
    "SceneRanges",
    "Stimuli",
    "StimulusKind",
    "TopDown",
    "Weights",
    "colour_contrast",
    "constraint_rows",
    "feature_matrix",
    "inhibition_decay",
    "inhibition_rise",
    "motion_contrast",
    "saliency",
    "shunt_time",
    "sigmoid",
    "skin_flag",
    "solve_weights",
    "target_colour_distance",
    "track_colour",
    "update_inhibition",
    "winner_take_all",
    # the image pipeline (Natale et al. 2007)
    "BlobFrame",
    "BlobIOR",
    "Blobs",
    "ImagePipeline",
    "LogPolarMap",
    "PipelineConfig",
    "blob_adjacency",
    "bottom_up_saliency",
    "cartesian_to_logpolar",
    "edge_map",
    "image",
    "logpolar_map",
    "logpolar_to_cartesian",
    "next_saccade",
    "opponent_channels",
    "opponent_colour",
    "to_cartesian",
    "to_logpolar",
    "top_down_saliency",
    "total_saliency",
    "watershed_blobs",
]
