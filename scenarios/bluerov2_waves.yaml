# Station keeping of the BlueROV2 Heavy (systems/bluerov2_heavy.yaml) 5 m below the still-water
# level in a JONSWAP sea (Hs 0.8 m, Tp 7 s) over a sheared current (the 1/7 power law, 0.25 m/s
# at the surface in 30 m of water) while its Alpha-5-class arm moves. Every body (the vehicle
# and each arm link) feels the flow at its own centre of buoyancy: the waves' orbital velocity
# and acceleration differ between the vehicle and the end effector (docs/environment.md).
format: uvmms-scenario/1
name: bluerov2_waves
description: >
  BlueROV2 Heavy holds its pose at 5 m depth (full PD, T200 limits +-40 N) in a JONSWAP sea
  (Hs 0.8 m, Tp 7 s, spread cos^4 about 30 deg) over a 1/7 power-law current, while the arm
  rolls (q1), lifts its upper arm (q2), bends the elbow (q3) and turns the wrist (q4).
system: ../systems/bluerov2_heavy.yaml
start_time: 0.0
stop_time: 20.0
step_size: 0.01                  # the gains of bluerov2_station_keeping.yaml: K_D h / J <= 0.3
integration_step: 0.001

initial_state:
  vehicle: {position: [0, 0, 5], rpy: [0, 0, 0]}
  arms:
    alpha: {q: [0, 0, 0, 0]}

vehicle_controller:
  enabled: true
  mode: full
  kp: [200, 200, 200, 50, 50, 50]
  kd: [100, 100, 150, 10, 10, 10]
  thrust_limits: paper

vehicle_reference: {x: 0, y: 0, z: 5, roll: 0, pitch: 0, yaw: 0}

arms:
  alpha:
    mode: joint
    gains:                       # those of bluerov2_station_keeping.yaml
      kp: [3.0, 5.0, 5.0, 1.0e-2]
      ki: [1.0, 2.0, 2.0, 0.0]
      kd: [0.3, 0.5, 0.5, 1.0e-3]
    reference:                   # one period of each sine, from and to its zeros
      q1: {type: sine, amplitude: 0.5, period: 6, phase: -pi/2, start: 1, end: 7}
      q2: {type: sine, amplitude: 0.6, period: 6, start: 6, end: 12}
      q3: {type: sine, amplitude: 0.8, period: 6, phase: pi/2, start: 11, end: 17}
      q4: {type: sine, amplitude: 1.5, period: 4, start: 15, end: 19}

flow:
  surface: 0.0                   # the still-water level is the world's z = 0 (NED: the vehicle is 5 m below)
  water_depth: 30.0
  stretching: wheeler
  parts:
    - type: power_law            # sheared current: 0.25 m/s north, 0.05 m/s east at the surface, 0 at the seabed
      velocity: [0.25, 0.05]
      exponent: 1/7
    - type: irregular_sea
      spectrum: jonswap
      significant_height: 0.8    # m
      peak_period: 7.0           # s
      gamma: 3.3
      direction: pi/6            # travelling toward 30 deg (north toward east)
      spreading: 4               # cos^4 about the mean direction
      components: 120
      seed: 2026

record:
  interval: 0.01
