name: foveal-radius
description: >-
  The realistic set-up (cup-seriation-realistic: acuity, the partner's gaze read from its head at
  3 degrees, shuffled cups and drawn programs) against the radius of the imitator's fovea,
  inside which a cup's colour and size are read exactly (1 to 10 degrees; the default 2.5), in
  every condition and both baselines, 5 seeds per point (120 runs). Does gaze following still
  help when the imitator must look to know, and how much of that rests on the fovea's size?
scenario: cup-seriation-realistic
grid:
  condition: [gaze, low-gain, no-gaze, scan, size-prior, random]
  agents.imitator.acuity.foveal_radius_deg: [1, 2.5, 5, 10]
seeds: 5
labels:
  agents.imitator.acuity.foveal_radius_deg: foveal radius (deg)
