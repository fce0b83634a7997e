name: cup-seriation-realistic
description: >-
  cup-seriation-drawn (shuffled cups, a demonstrated program drawn per seed from the 23
  sub-assembly orders, the two baselines beside the paper's four conditions) with an imitator
  that has to look in order to know: perception with acuity (position, colour and size noisier
  the farther from its line of sight, exact near the fovea), the partner's gaze read from its
  head while the head is in view with 3 degrees of noise, referring to the visible stimulus it
  points at most nearly (within 8 degrees), and a look at nested cups taken to refer to the
  stack (gaze_referent: stack). The demonstrator still reads the simulation.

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
    perception: acuity
    gaze_estimate: head
    gaze_noise_deg: 3.0
    gaze_match: angle
    gaze_referent: stack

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

# the paper's four conditions, then the two baselines with the gaze condition's eyes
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
