# The BlueROV2 Heavy (systems/bluerov2_heavy.yaml) on its tether in a current: it starts
# level at 10 m depth, 15 m north of its surface point, in a 0.2 m/s current toward the
# surface point (the tether streams from the vehicle toward it and pulls the vehicle
# with about 1 N), settles onto a flat seabed at 10.25 m (its hull's lower corners are
# 0.127 m below O_0) and reaches down with its raised arm toward an object on the bottom
# (the jaw stops 4 cm above it). The
# tether (50 segments) runs from the surface point to the top of the vehicle's stern and
# stays above the bottom (it has no contact with it); the bottom holds the vehicle
# through its lower hull corners (the eight corners of the hull box are its contact
# points, the default). docs/environment.md, "Tether" and "Seabed and contact".
format: uvmms-scenario/1
name: bluerov2_tether_seabed
description: >
  Tethered BlueROV2 Heavy in a 0.2 m/s current (20 m tether, 50 segments) lands on a flat seabed (10.25 m) and
  reaches down with its arm; the plots show the tether's shape and tension and the
  contact forces.
system: ../systems/bluerov2_heavy.yaml
start_time: 0.0
stop_time: 20.0
step_size: 0.01                  # as bluerov2_station_keeping.yaml (its loop bounds hold)
integration_step: 0.001

initial_state:
  vehicle: {position: [0, 0, 10.0], rpy: [0, 0, 0]}
  arms:
    alpha: {q: [0, -0.5, -1.0, 0]}   # the arm raised forward: its jaw level with O_0, clear of the bottom

vehicle_controller:
  enabled: true
  mode: full
  kp: [200, 200, 200, 50, 50, 50]   # the gains of bluerov2_station_keeping.yaml
  kd: [100, 100, 150, 10, 10, 10]
  thrust_limits: paper

# down 15 cm over 3..8 s: the reference is 2.7 cm below the resting depth, so the heave PD
# presses the vehicle onto the bottom with about 200 N/m * 0.027 m = 5 N
vehicle_reference:
  x: 0
  y: 0
  z: {type: ramp, slope: 0.03, t0: 3, offset: 10.0, start: 3, end: 8}
  roll: 0
  pitch: 0
  yaw: 0

arms:
  alpha:
    mode: joint
    # bluerov2_station_keeping.yaml's gains, K_D lower for the raised pose (its smaller joint
    # inertias; `uvmms validate` checks the sampled loops at h)
    gains:
      kp: [3.0, 5.0, 5.0, 1.0e-2]
      ki: [1.0, 2.0, 2.0, 0.0]
      kd: [0.15, 0.3, 0.25, 1.0e-3]
    # after the landing, reach down toward the object on the bottom in front of the vehicle:
    # the jaw from 10.13 m to 10.21 m deep, stopping 4 cm above the bottom (the arm has no
    # contact points of its own: docs/environment.md)
    reference:
      q1: 0
      q2: {type: ramp, slope: 0.025, t0: 8, offset: -0.5, start: 8, end: 12}
      q3: {type: ramp, slope: 0.0375, t0: 8, offset: -1.0, start: 8, end: 12}
      q4: 0

current:
  type: constant
  velocity: [-0.2, 0.0, 0.0]      # m/s, world: from the vehicle toward the surface point

tether:
  anchor: {position: [-15.0, 0.0, 0.0]}    # m, world NED: the surface point, 15 m astern
  attachment: {frame: vehicle, position: [-0.2, 0.0, -0.1]}  # m, vehicle axes: top of the stern
  length: 20.0                    # m (18.0 m from the surface point to the attachment at the start)
  segments: 50
  # [A] a slim ROV tether (of the Fathom Slim kind): 7.6 mm, about neutral in fresh water
  # (rho A = 45 g/m against 50 g/m), an aramid strength member of EA ~ 1e4 N
  diameter: 0.0076
  mass_per_length: 0.05
  EA: 1.0e4
  damping: 5.0                    # N s: axial damping (tension per strain rate)
  drag: {normal: 1.2, tangential: 0.008}
  added_mass: {normal: 1.0, tangential: 0.0}

seabed:
  depth: 10.25                    # m
  contact:
    # per contact point; a held contact needs k h < 2 c (here 100 < 200): docs/environment.md
    stiffness: 1.0e4              # N/m
    damping: 100.0                # N s/m
    friction: 0.5
    slip_velocity: 0.05           # m/s: held friction acts as mu f_n / v_eps of damping

record:
  interval: 0.05
