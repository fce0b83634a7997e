name: gaze-noise
description: >-
  The realistic set-up (cup-seriation-realistic: acuity, the partner's gaze read from its head,
  shuffled cups and drawn programs) against the noise of the head reading, 0 to 24 degrees per
  axis, in every condition and both baselines (no-gaze and scan read no gaze: their curves are
  the floor; the baselines never use what they watched: theirs are chance), 5 seeds per point
  (150 runs). Where the gaze condition's curves fall to no-gaze's is the noise at which gaze
  following stops helping; the report names it.
scenario: cup-seriation-realistic
grid:
  condition: [gaze, low-gain, no-gaze, scan, size-prior, random]
  agents.imitator.gaze_noise_deg: [0, 3, 6, 12, 24]
seeds: 5
labels:
  agents.imitator.gaze_noise_deg: gaze reading noise (deg per axis)
