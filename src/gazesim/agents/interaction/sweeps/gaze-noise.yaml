name: gaze-noise
description: >-
  The partner's gaze read from its head (gaze_estimate: head) instead of the paper's oracle,
  against the noise of that reading, 0 to 12 degrees per axis, in the gaze, low-gain and
  no-gaze conditions (no-gaze: the floor, which reads no gaze), 10 seeds per point (120 runs).
  Where the gaze condition's curves meet no-gaze's is the noise at which gaze following stops
  helping.
scenario: cup-seriation
grid:
  condition: [gaze, low-gain, no-gaze]
  agents.imitator.gaze_noise_deg: [0, 3, 6, 12]
fixed:
  agents.imitator.gaze_estimate: head
seeds: 10
labels:
  agents.imitator.gaze_noise_deg: gaze reading noise (deg per axis)
