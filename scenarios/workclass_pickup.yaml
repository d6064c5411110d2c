# Issue 24's case: a 2 kg box picked up from a world fixture at 1 s by the left 6-joint arm
# (an inelastic impact through the whole system's inertia) and released at 3 s; the right arm
# holds. No drag on the box (the monolithic reference merges it into the last link).
format: uvmms-scenario/1
name: workclass_pickup
description: A work-class vehicle holds station; its left 6-joint arm picks up a 2
  kg box from a fixture at 1 s and releases it at 3 s while the right arm holds.
system: ../systems/workclass_two_arms.yaml
start_time: 0.0
stop_time: 5.0
step_size: 0.002
integration_step: 0.001
initial_state:
  vehicle:
    position:
    - 0
    - 0
    - 0
    rpy:
    - 0
    - 0
    - 0
  arms:
    left:
      q:
      - 0
      - 0.3
      - 0.6
      - 0
      - 0.6
      - 0
    right:
      q:
      - 0
      - 0.3
      - 0.6
      - 0
      - 0.6
      - 0
vehicle_controller:
  enabled: true
  mode: full
  kp:
  - 5000
  - 5000
  - 5000
  - 20000
  - 20000
  - 20000
  kd:
  - 3000
  - 3000
  - 3000
  - 3000
  - 3000
  - 3000
  thrust_limits: paper
vehicle_reference:
  x: 0
  y: 0
  z: 0
  roll: 0
  pitch: 0
  yaw: 0
arms:
  left:
    mode: joint
    gains:
      kp:
      - 150
      - 250
      - 150
      - 8
      - 6
      - 0.8
      ki:
      - 0
      - 0
      - 0
      - 0
      - 0
      - 0
      kd:
      - 15
      - 25
      - 15
      - 0.6
      - 0.4
      - 0.05
    feedforward: gravity
    start: equilibrium
    effort_limit: system
    reference:
      q1: 0
      q2: 0.3
      q3: 0.6
      q4: 0
      q5: 0.6
      q6: 0
  right:
    mode: joint
    gains:
      kp:
      - 150
      - 250
      - 150
      - 8
      - 6
      - 0.8
      ki:
      - 0
      - 0
      - 0
      - 0
      - 0
      - 0
      kd:
      - 15
      - 25
      - 15
      - 0.6
      - 0.4
      - 0.05
    feedforward: gravity
    start: equilibrium
    effort_limit: system
    reference:
      q1: 0
      q2: 0.3
      q3: 0.6
      q4: 0
      q5: 0.6
      q6: 0
payload:
  arm: left
  fixture: world
  pickup:
    at: 1.0
    tolerance:
      position: 0.05
      angle: 0.2
  release_time: 3.0
  grasp:
    position:
    - 0
    - 0
    - -0.05
  body:
    mass: 2.0
    inertia:
    - - 0.00333
      - 0
      - 0
    - - 0
      - 0.00333
      - 0
    - - 0
      - 0
      - 0.00333
    center_of_gravity:
    - 0
    - 0
    - 0
    shape:
      type: box
      size:
      - 0.1
      - 0.1
      - 0.1
      drag_coefficients:
      - 0
      - 0
      - 0
record:
  interval: 0.01
