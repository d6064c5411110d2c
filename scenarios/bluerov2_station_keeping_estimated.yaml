# Station keeping of the BlueROV2 Heavy (systems/bluerov2_heavy.yaml) while its Alpha-5-class
# arm moves: the vehicle PD holds all six DOF at the origin, the arm's four joints track
# sines one after another, and a slowly varying current (first-order Gauss-Markov) pushes
# the vehicle. What the vehicle feels is the arm's reaction and the current.
# As scenarios/bluerov2_station_keeping.yaml, but the vehicle PD closes its loop on the
# estimate of an error-state Kalman filter over the default sensors (IMU, depth, compass,
# DVL, USBL; docs/sensors.md) instead of the exact state.
format: uvmms-scenario/1
name: bluerov2_station_keeping_estimated
description: >
  BlueROV2 Heavy holds its pose (full PD, T200 limits +-40 N) while the arm rolls (q1),
  lifts its upper arm (q2), bends the elbow (q3) and turns the wrist (q4), in a 0.1 m/s
  Gauss-Markov current, on the estimate of an error-state Kalman filter over noisy sensors
  (IMU, depth, compass, DVL at 4 Hz, USBL at 1 Hz with 0.2 s latency).
system: ../systems/bluerov2_heavy.yaml
start_time: 0.0
stop_time: 30.0
# Control (= co-simulation macro) step 10 ms: every loop below has K_D h / J <= 0.3
# (vehicle roll 10 * 0.01 / (0.26 + 0.189) kg m^2 = 0.22; the wrist 1e-3 * 0.01 / 7e-5 = 0.14).
step_size: 0.01
integration_step: 0.001          # RK4 step of the monolithic reference and the units' substeps

initial_state:                   # at rest at the origin, level; upper arm forward, forearm down
  vehicle: {position: [0, 0, 0], rpy: [0, 0, 0]}
  arms:
    alpha: {q: [0, 0, 0, 0]}

sensors: default                 # the default suite of uvmms_sensors/defaults.py (docs/sensors.md)

vehicle_controller:
  feedback: estimated            # the PD reads the estimator's pose and twist
  enabled: true
  mode: full
  # Chosen for this vehicle (no published gains): position omega ~ 3 rad/s, damping ~ 0.9
  # (surge m + X_udot = 19.9 kg, heave 32.2 kg); attitude omega ~ 11 rad/s (pitch
  # 0.23 + 0.135 kg m^2). The arm's net weight (4.6 N, 0.3 m ahead of the CoG) needs a
  # steady 1.4 N m of pitch moment and 5.6 N of heave thrust (vehicle and arm together):
  # offsets of about 1.5 deg and 2.8 cm for these proportional gains (no integral action).
  kp: [200, 200, 200, 50, 50, 50]
  kd: [100, 100, 150, 10, 10, 10]
  thrust_limits: paper           # the system file's: +-40 N per T200

vehicle_reference: {x: 0, y: 0, z: 0, roll: 0, pitch: 0, yaw: 0}

arms:
  alpha:
    mode: joint
    # Chosen for the arm (joint inertias with added mass about 0.03 kg m^2 for q1-q3,
    # 7e-5 kg m^2 for the wrist roll q4): omega ~ 13 rad/s, damping ~ 0.8; integral action
    # on q1-q3 removes the gravity offset (stable: K_D K_P > J K_I).
    gains:
      kp: [3.0, 5.0, 5.0, 1.0e-2]
      ki: [1.0, 2.0, 2.0, 0.0]
      kd: [0.3, 0.5, 0.5, 1.0e-3]
    # One period of each sine, starting and ending at its zeros (the phase makes
    # sin(2 pi t / period + phase) zero at the window's start; t is the scenario time), so
    # the references are continuous; their rates jump at the edges.
    reference:
      q1: {type: sine, amplitude: 0.5, period: 8, phase: -pi/2, start: 2, end: 10}   # roll the arm
      q2: {type: sine, amplitude: 0.6, period: 8, start: 8, end: 16}                 # lift the upper arm
      q3: {type: sine, amplitude: 0.8, period: 8, phase: pi/2, start: 14, end: 22}   # bend the elbow
      q4: {type: sine, amplitude: 1.5, period: 4, start: 20, end: 28}                # turn the wrist

current:                         # 0.1 m/s mean surge current, slowly varying (correlation time 20 s)
  type: gauss_markov
  mean: [0.1, 0.0, 0.0]
  std: [0.03, 0.03, 0.01]        # m/s, stationary standard deviation
  mu: 0.05                       # 1/s
  seed: 2024
  min: [0.0, -0.1, -0.03]
  max: [0.2, 0.1, 0.03]

record:
  interval: 0.01
