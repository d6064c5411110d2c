# BlueROV2 Heavy (systems/bluerov2_heavy.yaml's vehicle, the same numbers and sources) with
# its thrusters given by position and direction, carrying the Alpha 5-class arm of
# systems/arms/alpha5_class.urdf.xacro read from its URDF (docs/urdf.md).
#
# Sources: [vB], [Wu], [BR] as in systems/bluerov2_heavy.yaml (von Benzon et al. 2022;
# Wu 2018; Blue Robotics' technical details); the arm's sources are in its URDF file.
format: uvmms-system/1
name: bluerov2_heavy_urdf_alpha5
# the arm trims the vehicle nose down against [vB]'s small righting lever, as in
# systems/bluerov2_heavy.yaml; the scenarios' attitude PD holds it level
accept_warnings: [vehicle.body.center_of_buoyancy]

environment:
  gravity: 9.81                      # m/s^2 ([vB] uses 9.82; 0.1 % less weight and buoyancy alike)
  fluid_density: 1000.0              # kg/m^3, fresh water as in [vB]'s test tank ([Wu])
  fluid_velocity: [0.0, 0.0, 0.0]    # m/s; scenarios set a current of their own
  fluid_acceleration: [0.0, 0.0, 0.0]

vehicle:
  fixed: false
  geometry: {size: [0.457, 0.575, 0.254], center: [0.0, 0.0, 0.0]}   # the frame [BR], centred on the CoG [A]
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
    # [vB]/[Wu]'s thruster positions (m, in O_0 at the CoG) and thrust directions: 1-4
    # horizontal, vectored at 45 deg in the plane z = 0; 5-8 vertical, thrust up (-z).
    # Their columns [d; r x d] are [vB]'s T (systems/bluerov2_heavy.yaml) before its
    # rounding to four digits: yaw lever 0.7071 (0.156 + 0.111) = 0.188796 m (0.1888 there).
    # [vB]'s T200 model saturates at +-40 N.
    - {name: t1, position: [ 0.156,  0.111, 0.0], direction: [ 0.7071, -0.7071,  0.0], min_force: -40, max_force: 40}
    - {name: t2, position: [ 0.156, -0.111, 0.0], direction: [ 0.7071,  0.7071,  0.0], min_force: -40, max_force: 40}
    - {name: t3, position: [-0.156,  0.111, 0.0], direction: [-0.7071, -0.7071,  0.0], min_force: -40, max_force: 40}
    - {name: t4, position: [-0.156, -0.111, 0.0], direction: [-0.7071,  0.7071,  0.0], min_force: -40, max_force: 40}
    - {name: t5, position: [ 0.120, -0.218, 0.0], direction: [ 0.0,     0.0,    -1.0], min_force: -40, max_force: 40}
    - {name: t6, position: [-0.120, -0.218, 0.0], direction: [ 0.0,     0.0,    -1.0], min_force: -40, max_force: 40}
    - {name: t7, position: [ 0.120,  0.218, 0.0], direction: [ 0.0,     0.0,    -1.0], min_force: -40, max_force: 40}
    - {name: t8, position: [-0.120,  0.218, 0.0], direction: [ 0.0,     0.0,    -1.0], min_force: -40, max_force: 40}

manipulators:
  - name: alpha
    # Mounted under the front of the frame as in systems/bluerov2_heavy.yaml [A]: the arm's
    # base link 0.20 m forward of the CoG and 0.10 m below it, its z axis (the roll axis E)
    # pointing forward.
    attachment: {position: [0.20, 0.0, 0.10], rpy: [0, pi/2, 0]}
    # the URDF's joint ranges (0 .. 6.3 rad, the vendor's encoder convention) stay comments:
    # no stop stiffness is given, the joints are free as in the paper's system
    urdf: {file: arms/alpha5_class.urdf.xacro, base_link: alpha_base_link, tip_link: alpha_jaw_tip}
