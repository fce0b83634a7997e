name: link-share
description: >-
  The precedence link's cut-off, an input (the attention-framework paper, n.d., gives no
  number): the share of the imitator's object gaze during a demonstrated action that the
  action's cup and goal must have had for the link to hold, from 0.3 to 0.7, in the paper's
  four conditions, 10 seeds per point (200 runs). The paper's low-gain effect ("cannot select
  the relevant stimuli", fig. 3b) should not hang on one value of it.
scenario: cup-seriation
grid:
  condition: [gaze, low-gain, no-gaze, scan]
  agents.imitator.link_share: [0.3, 0.4, 0.5, 0.6, 0.7]
seeds: 10
labels:
  agents.imitator.link_share: link cut-off (share of object gaze)
