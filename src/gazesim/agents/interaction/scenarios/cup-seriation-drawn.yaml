name: cup-seriation-drawn
description: >-
  cup-seriation with demonstrations that need watching: each seed shuffles the cups' order
  along their row and draws the demonstrated program from the 23 sub-assembly orders of the
  four steps (1→2 first, or 4→5 first, …), so that no size prior can guess it. Beside the
  paper's four conditions, two imitators that never use what they watched: size-prior (the
  canonical order 1→2, 2→3, 3→4, 4→5) and random (a sub-assembly order of their own, drawn);
  both recover the demonstrated program with chance 1/23. Perception is still the paper's
  ideal read of the simulation.

agents:
  demonstrator:
    role: demonstrator
    gaze_signal: false
    attention: {preset: demonstrator}
  imitator:
    role: imitator
    stage: subassembly
    gaze_signal: true
    attention: {preset: gaze}

task:
  kind: seriation
  shuffle_cups: true
  draw_program: true
  steps:
    - {action: place-into, object: cup1, target: cup2}
    - {action: place-into, object: cup2, target: cup3}
    - {action: place-into, object: cup3, target: cup4}
    - {action: place-into, object: cup4, target: cup5}

timing:
  demonstration_s: 40
  settle_s: 0.75
  imitation_s: 45

# the paper's four conditions (as in cup-seriation), then the two baselines with the gaze condition's eyes
conditions:
  gaze:
    agents: {imitator: {gaze_signal: true, attention: {preset: gaze}}}
  no-gaze:
    agents: {imitator: {gaze_signal: false, attention: {preset: no-gaze}}}
  scan:
    agents: {imitator: {gaze_signal: false, attention: {preset: scan}}}
  low-gain:
    agents: {imitator: {gaze_signal: true, attention: {preset: low-gain}}}
  size-prior:
    agents: {imitator: {gaze_signal: true, attention: {preset: gaze}, baseline: size-prior}}
  random:
    agents: {imitator: {gaze_signal: true, attention: {preset: gaze}, baseline: random}}

default_conditions: [gaze, no-gaze, scan, low-gain, size-prior, random]
seeds: [0, 1, 2]
