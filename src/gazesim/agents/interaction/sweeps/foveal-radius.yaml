name: foveal-radius
description: >-
  The imitator with sight that falls off with eccentricity (perception: acuity) instead of the
  paper's ideal read of the simulation, against the radius of its fovea, inside which a cup's
  colour and size are read exactly (1 to 10 degrees; the default 2.5), on demonstrations that
  need watching (cup-seriation-drawn), in the gaze, low-gain and no-gaze conditions, 5 seeds
  per point (60 runs). Does gaze following still help when the imitator must look to know?
scenario: cup-seriation-drawn
grid:
  condition: [gaze, low-gain, no-gaze]
  agents.imitator.acuity.foveal_radius_deg: [1, 2.5, 5, 10]
set:
  agents.imitator.perception: acuity
seeds: 5
labels:
  agents.imitator.acuity.foveal_radius_deg: foveal radius (deg)
