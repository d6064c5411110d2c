# BlueROV2 Heavy (Blue Robotics, eight T200 thrusters) carrying one light-duty electric arm
# of the Reach Alpha 5 kind (four revolute joints and a gripper), with Fossen hydrodynamics.
#
# Sources (each number below names its own):
#   [vB]  von Benzon, Sorensen, Uth, Ouerdane, Fossen and Pedersen, "An Open-Source
#         Benchmark Simulator: Control of a BlueROV2 Underwater Robot", J. Mar. Sci. Eng.
#         2022, 10, 1898: rigid-body, added-mass, damping and restoring parameters and the
#         thruster allocation matrix of the BlueROV2 Heavy, taken from
#   [Wu]  C.-J. Wu, "6-DoF Modelling and Control of a Remotely Operated Vehicle", PhD
#         thesis, Flinders University, 2018 (identified in a test tank).
#   [BR]  Blue Robotics, BlueROV2 Heavy technical details: 457 x 575 x 254 mm frame.
#   [RA]  Reach Robotics' published description of the Alpha 5 (5 functions, about 0.4 m
#         reach): link lengths and module masses as in its kinematic description
#         (bpl_alpha_description), rounded to the millimetre / gram. Only the base
#         module's mass (0.341 kg, here part of the vehicle) was checked against that
#         text when this file was written; treat the other [RA] values as close to, not
#         certainly equal to, the published ones.
#   [A]   assumed here where none of these gives a number (said so at the number).
#
# Frames (docs/conventions.md): world NED; vehicle frame O_0 at the CoG, x forward,
# y starboard, z down (Fossen's body frame, as in [vB]). SI units everywhere.
# The paper's model of León-González et al. is replaced by Fossen's for the vehicle
# (hydrodynamics block) and by shape-derived Fossen terms for the links (shape blocks);
# see docs/hydrodynamics.md.
format: uvmms-system/1
name: bluerov2_heavy_alpha5
# At rest the arm's net weight (4.6 N, 0.3 m ahead of the CoG) trims the vehicle 33 deg nose
# down against the small righting lever of [vB]'s 1 cm CoB offset: true of these published
# numbers (a real vehicle with an arm gets foam); the scenarios' attitude PD holds it level.
accept_warnings: [vehicle.body.center_of_buoyancy]

environment:
  gravity: 9.81                      # m/s^2 ([vB] uses 9.82; 0.1 % less weight and buoyancy alike)
  fluid_density: 1000.0              # kg/m^3, fresh water as in [vB]'s test tank ([Wu])
  fluid_velocity: [0.0, 0.0, 0.0]    # m/s; scenarios set a current of their own
  fluid_acceleration: [0.0, 0.0, 0.0]

vehicle:
  fixed: false
  # the hull for viewers (uvmms animate, export-urdf): the 457 x 575 x 254 mm frame [BR],
  # centred on the CoG [A]
  geometry: {size: [0.457, 0.575, 0.254], center: [0.0, 0.0, 0.0]}
  body:
    mass: 13.5                       # kg [vB, Wu]: the Heavy with its battery, no arm
    inertia: [0.26, 0.23, 0.37]      # kg m^2, I_x, I_y, I_z about the CoG [vB, Wu]; products 0 [vB]
    center_of_gravity: [0.0, 0.0, 0.0]      # m, r_g = 0: O_0 is the CoG [vB]
    volume: 0.0134                   # m^3 [vB]: rho V = 13.4 kg, 0.1 kg (1 N) negatively buoyant alone
    center_of_buoyancy: [0.0, 0.0, -0.01]   # m, z_b = -0.01: 1 cm above the CoG [vB]
    hydrodynamics:
      model: fossen
      reference_point: [0.0, 0.0, 0.0]      # m: the coefficients of [vB] are about the CoG
      reference_rpy: [0.0, 0.0, 0.0]
      # [vB] Table (from [Wu]) prints magnitudes; as hydrodynamic derivatives they are negative
      added_mass: {X_udot: -6.36, Y_vdot: -7.12, Z_wdot: -18.68, K_pdot: -0.189, M_qdot: -0.135, N_rdot: -0.222}
      linear_damping: {X_u: -13.7, Y_v: 0, Z_w: -33.0, K_p: 0, M_q: -0.8, N_r: 0}
      quadratic_damping: {X_u|u|: -141.0, Y_v|v|: -217.0, Z_w|w|: -190.0, K_p|p|: -1.19, M_q|q|: -0.47, N_r|r|: -1.5}
  thrusters:
    # T(alpha) of [vB] (from [Wu]): rows Fx Fy Fz Mx My Mz, columns thrusters 1..8; the
    # wrench acts at O_0 in vehicle axes (moment rows in m). Thruster positions that give
    # exactly these columns (r x f with unit directions f):
    #   1-4 horizontal, vectored at 45 deg, in the plane z = 0, at x = +-0.156, y = +-0.111 m:
    #     1 (+0.156, +0.111) f (cos45, -sin45, 0)   2 (+0.156, -0.111) f (cos45, sin45, 0)
    #     3 (-0.156, +0.111) f (-cos45, -sin45, 0)  4 (-0.156, -0.111) f (-cos45, sin45, 0)
    #   (lever arm of each: 0.7071 (0.156 + 0.111) = 0.1888 m, [vB]'s yaw entry)
    #   5-8 vertical, thrust up (-z), at x = +-0.120, y = +-0.218 m:
    #     5 (+0.120, -0.218)  6 (-0.120, -0.218)  7 (+0.120, +0.218)  8 (-0.120, +0.218)
    # [vB] puts every thruster in the CoG's horizontal plane (no Mx/My from thrusters 1-4).
    configuration:
      - [ 0.7071,  0.7071, -0.7071, -0.7071,  0.0,    0.0,    0.0,    0.0  ]   # Fx
      - [-0.7071,  0.7071, -0.7071,  0.7071,  0.0,    0.0,    0.0,    0.0  ]   # Fy
      - [ 0.0,     0.0,     0.0,     0.0,    -1.0,   -1.0,   -1.0,   -1.0  ]   # Fz
      - [ 0.0,     0.0,     0.0,     0.0,     0.218,  0.218, -0.218, -0.218]   # Mx
      - [ 0.0,     0.0,     0.0,     0.0,     0.120, -0.120,  0.120, -0.120]   # My
      - [-0.1888,  0.1888,  0.1888, -0.1888,  0.0,    0.0,    0.0,    0.0  ]   # Mz
    # [vB]'s T200 model saturates at +-40 N (thrust = 80 / (1 + exp(-4 a^3)) - 40 N)
    min_force: -40.0
    max_force: 40.0

# The arm: four revolute joints of an Alpha 5 [RA] (E: base roll about the arm's long
# axis, D: shoulder, C: elbow, B: wrist roll; the jaws A are part of link 4 and not
# actuated here). Each link is a 40 mm diameter cylinder [A: the Alpha 5 housings are
# about that size] whose volume, CoB, added mass and quadratic drag come from its shape
# (docs/hydrodynamics.md); drag coefficient 1.1 across a cylinder [A: a circular cylinder
# at Re ~ 1e4], 0.9 along it [A]. Mass from [RA], CoG at the cylinder's centre and inertia
# of a uniform solid cylinder [A]:
#   I_axial = m r^2 / 2,  I_transverse = m (3 r^2 + L^2) / 12,  r = 0.02 m.
manipulators:
  - name: alpha
    # Mounted under the front of the frame [A: the usual place for an Alpha on a Heavy]:
    # 0.20 m forward of the CoG (the frame ends at 0.2285 m [BR]) and 0.10 m below it;
    # A's z axis points forward (rpy pitch pi/2: x_A up, y_A starboard, z_A forward).
    attachment: {position: [0.20, 0.0, 0.10], rpy: [0, pi/2, 0]}
    joints:
      # E: roll about z_A (forward); frame 1 sits 0.046 m ahead of the mount [RA]
      - type: revolute
        dh: {alpha: 0, a: 0, theta: 0, d: 0.046}
        link:                        # base-to-shoulder housing, L = 0.046 m, along z1 (back to the mount)
          mass: 0.194                # kg [RA]
          inertia: [5.36e-5, 5.36e-5, 3.88e-5]   # kg m^2: m (3 r^2 + L^2) / 12 twice, m r^2 / 2
          center_of_gravity: [0.0, 0.0, -0.023]
          shape: {type: cylinder, radius: 0.02, length: 0.046, axis: z, center: [0.0, 0.0, -0.023],
                 drag_coefficient: 1.1, axial_drag_coefficient: 0.9}
      # D: shoulder, 0.020 m off the roll axis [RA]; its axis is -y of frame 1; theta pi/2
      # turns x2 forward, so at q2 = 0 the upper arm points straight ahead
      - type: revolute
        dh: {alpha: pi/2, a: 0.020, theta: pi/2, d: 0}
        link:                        # upper arm, L = 0.150 m [RA], along x2
          mass: 0.429                # kg [RA]
          inertia: [8.58e-5, 8.47e-4, 8.47e-4]
          center_of_gravity: [0.075, 0.0, 0.0]
          shape: {type: cylinder, radius: 0.02, length: 0.150, axis: x, center: [0.075, 0.0, 0.0],
                 drag_coefficient: 1.1, axial_drag_coefficient: 0.9}
      # C: elbow, parallel to D, at the end of the upper arm [RA]
      - type: revolute
        dh: {alpha: 0, a: 0.150, theta: 0, d: 0}
        link:                        # forearm, L = 0.180 m [RA], along y3 (down at q3 = 0), 0.020 m off the elbow axis
          mass: 0.115                # kg [RA]
          inertia: [3.22e-4, 2.30e-5, 3.22e-4]
          center_of_gravity: [0.020, 0.090, 0.0]
          shape: {type: cylinder, radius: 0.02, length: 0.180, axis: y, center: [0.020, 0.090, 0.0],
                 drag_coefficient: 1.1, axial_drag_coefficient: 0.9}
      # B: wrist roll about the forearm (z4 = y3), at its end [RA]
      - type: revolute
        dh: {alpha: -pi/2, a: 0.020, theta: 0, d: 0.180}
        link:                        # wrist and jaws, L = 0.100 m [A], along z4
          mass: 0.333                # kg [RA]
          inertia: [3.11e-4, 3.11e-4, 6.66e-5]
          center_of_gravity: [0.0, 0.0, 0.050]
          shape: {type: cylinder, radius: 0.02, length: 0.100, axis: z, center: [0.0, 0.0, 0.050],
                 drag_coefficient: 1.1, axial_drag_coefficient: 0.9}
    end_effector: [0.0, 0.0, 0.100]  # m, jaw tip in frame 4 [A]
