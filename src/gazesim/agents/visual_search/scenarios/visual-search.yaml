name: visual-search
description: >-
  Natale et al.'s (2007; 2005) Babybot: it learns its hand by waving it and its reach by tracking it, then
  explores a toy put in its hand, releases it, searches the table for it through a log-polar
  camera (colour proto-objects, bottom-up and top-down saliency), reaches, grasps and checks it
  holds it; the toy car and toy airplane among distractor blocks, 50 sessions each (Natale et al. 2007, Table 1).

# the table as the experimenter lays it out first; every session lays it out anew at random
world:
  cups: []
  blocks:
  - id: block-red
    size: [0.06, 0.06, 0.05]
    colour: [0.85, 0.1, 0.1]
    position: [0.0941, 0.2885]
    yaw_deg: 15.705
    mass: 0.25
  - id: block-blue
    size: [0.05, 0.05, 0.06]
    colour: [0.15, 0.3, 0.85]
    position: [0.1992, 0.3369]
    yaw_deg: -179.0141
    mass: 0.2
  - id: block-green
    size: [0.06, 0.05, 0.045]
    colour: [0.15, 0.7, 0.2]
    position: [0.1744, -0.1012]
    yaw_deg: 82.676
    mass: 0.12
  - id: block-yellow
    size: [0.05, 0.07, 0.04]
    colour: [0.95, 0.85, 0.1]
    position: [0.0353, -0.1041]
    yaw_deg: -135.258
    mass: 0.3
  ball: null
  toys:
  - id: toy-car
    parts:
    - size: [0.12, 0.07, 0.035]
      offset: [0.0, 0.0, 0.0325]
      colour: [0.85, 0.1, 0.1]
    - size: [0.05, 0.058, 0.03]
      offset: [-0.03, 0.0, 0.065]
      colour: [0.2, 0.75, 0.95]
    - size: [0.026, 0.012, 0.022]
      offset: [-0.04, -0.041, 0.011]
      colour: [0.08, 0.08, 0.1]
    - size: [0.026, 0.012, 0.022]
      offset: [-0.04, 0.041, 0.011]
      colour: [0.08, 0.08, 0.1]
    - size: [0.026, 0.012, 0.022]
      offset: [0.04, -0.041, 0.011]
      colour: [0.08, 0.08, 0.1]
    - size: [0.026, 0.012, 0.022]
      offset: [0.04, 0.041, 0.011]
      colour: [0.08, 0.08, 0.1]
    position: [0.1038, 0.0267]
    yaw_deg: -165.2495
    mass: 0.15
  - id: toy-airplane
    parts:
    - size: [0.13, 0.045, 0.04]
      offset: [0.0, 0.0, 0.03]
      colour: [0.15, 0.3, 0.85]
    - size: [0.05, 0.2, 0.008]
      offset: [0.01, 0.0, 0.014]
      colour: [0.62, 0.62, 0.45]
    - size: [0.025, 0.008, 0.035]
      offset: [-0.055, 0.0, 0.0675]
      colour: [0.62, 0.62, 0.45]
    position: [-0.0947, 0.2861]
    yaw_deg: 148.592
    mass: 0.08
  humanoids:
  - name: babybot
    role: robot
    position: [0.47, 0.0]
    yaw_deg: 180.0
    torso_depth: 0.1
    fingers: true

agents:
  babybot: {role: robot, gaze_signal: false}

task:
  kind: visual-search
  targets: [toy-car, toy-airplane]
  sessions_per_target: 50
  top_down_weight: 1.0

# S = a S_td + b S_bu with b = 1: a is the top-down weight
conditions:
  balanced: {}
  bottom-up:
    task: {top_down_weight: 0.0}
  top-down:
    task: {top_down_weight: 3.0}

default_conditions: [balanced, bottom-up, top-down]
seeds: [0]
