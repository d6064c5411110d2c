# A neutrally buoyant sample (a 0.1 m sphere, added mass from its shape) sinking slowly
# past arm 1's end effector is picked up at t1 = 0.2 s (an inelastic attachment: it takes
# the end effector's pose and twist at once, its momentum jump is the payload unit's
# `impulse`) and released at t2 = 1.2 s, while the vehicle holds station and every arm
# holds q = 0. Refined approach: one FMU per link, the sample's FMU at arm 1's last link.
format: uvmms-scenario/1
name: payload_pickup
description: >
  A neutrally buoyant sample sinking at 5 cm/s past arm 1's end effector, picked up at
  0.2 s and released at 1.2 s while the vehicle holds station (refined approach).
system: ../systems/paper_uvmms.yaml
approach: refined
start_time: 0.0
stop_time: 2.0
step_size: 0.002                 # the Table 4 attitude PD needs <= ~5 ms
integration_step: 0.001

initial_state:
  vehicle: {position: [0, 0, 0], rpy: [0, 0, 0], twist: [0, 0, 0, 0, 0, 0]}

vehicle_controller:
  enabled: true
  mode: full
  dof_mask: [true, true, true, true, true, true]
  kp: [300, 500, 300, 300, 300, 300]   # Table 4
  kd: [100, 100, 100, 100, 100, 100]
  thrust_limits: paper

vehicle_reference: {x: 0, y: 0, z: 0, roll: 0, pitch: 0, yaw: 0}   # station: the initial pose

definitions:
  arm: &arm
    mode: joint
    gains:
      kp: [5.0e-3, 8.0e-1, 5.0e-1]   # Table 5 (q1 as PD, as in 6.5)
      ki: [0.0,    5.0e-2, 1.0e-1]
      kd: [3.0e-3, 4.0e-4, 5.0e-1]
    effort_limit: system
    reference: {q1: 0, q2: 0, q3: 0}

arms:
  arm1: *arm
  arm2: *arm
  arm3: *arm
  arm4: *arm

# Free until pickup_time, from initial_state (absent: the end-effector frame at the
# scenario's initial state, at rest); here the sample starts there, sinking at 5 cm/s
# (twist [omega; v] in its axes = the last link's: at q = 0 its x axis points down). Mass rho V of a 0.05 m
# radius sphere (neutral); no drag, so that the carried sample merges exactly into the
# last link of the monolithic reference (docs/approaches.md, Payloads).
payload:
  arm: arm1
  pickup_time: 0.2
  pickup: {tolerance: {position: 0.015}}   # by 0.2 s it has sunk 10 mm from the jaw
  release_time: 1.2
  initial_state: {twist: [0, 0, 0, 0.05, 0, 0]}
  body:
    mass: 0.5235987756
    inertia: [[5.236e-4, 0, 0], [0, 5.236e-4, 0], [0, 0, 5.236e-4]]
    center_of_gravity: [0, 0, 0]
    shape: {type: sphere, radius: 0.05, drag_coefficient: 0.0}

record:
  interval: 0.01
