# A work-class ROV (150 kg) with two 6-joint arms (left, right): the system of issue 24's
# pick-up and release case (scenarios/workclass_pickup.yaml). Values are plausible, not a
# particular vehicle's.
format: uvmms-system/1
name: workclass_two_arms
environment:
  gravity: 9.81
  fluid_density: 1000.0
  fluid_velocity:
  - 0.0
  - 0.0
  - 0.0
  fluid_acceleration:
  - 0.0
  - 0.0
  - 0.0
vehicle:
  fixed: false
  body:
    mass: 150.0
    inertia:
    - 12.0
    - 20.0
    - 20.0
    center_of_gravity:
    - 0
    - 0
    - 0.05
    volume: 0.165
    center_of_buoyancy:
    - 0
    - 0
    - -0.2
    added_inertia:
    - 6.0
    - 10.0
    - 10.0
    linear_damping:
    - 80.0
    - 120.0
    - 150.0
    angular_damping:
    - 20.0
    - 30.0
    - 30.0
  thrusters:
    configuration:
    - - 0.7071
      - 0.7071
      - -0.7071
      - -0.7071
      - 0.0
      - 0.0
      - 0.0
      - 0.0
    - - -0.7071
      - 0.7071
      - -0.7071
      - 0.7071
      - 0.0
      - 0.0
      - 0.0
      - 0.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.0
      - -1.0
      - 1.0
      - 1.0
      - -1.0
    - - 0.06
      - -0.06
      - 0.06
      - -0.06
      - -0.218
      - -0.218
      - 0.218
      - 0.218
    - - 0.06
      - 0.06
      - -0.06
      - -0.06
      - 0.12
      - -0.12
      - 0.12
      - -0.12
    - - -0.1888
      - 0.1888
      - 0.1888
      - -0.1888
      - 0.0
      - 0.0
      - 0.0
      - 0.0
    min_force: -500.0
    max_force: 500.0
manipulators:
- name: left
  attachment:
    position:
    - 0.6
    - -0.3
    - 0.25
    rpy:
    - 3.141592653589793
    - 0
    - 0
  joints:
  - type: revolute
    dh:
      alpha: 0
      a: 0
      theta: 0
      d: 0.12
    link: &id007
      mass: 3.0
      inertia:
      - 0.005399999999999999
      - 0.005399999999999999
      - 0.0026999999999999997
      center_of_gravity: &id001
      - 0
      - 0
      - -0.05
      volume: 0.0012
      center_of_buoyancy: *id001
      added_inertia:
      - 0.00108
      - 0.00108
      - 0.00108
      linear_damping:
      - 6.0
      - 6.0
      - 6.0
      angular_damping:
      - 0.06
      - 0.06
      - 0.06
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: -1.5707963267948966
      a: 0.05
      theta: -1.5707963267948966
      d: 0
    link: &id008
      mass: 4.0
      inertia:
      - 0.0072
      - 0.0072
      - 0.0036
      center_of_gravity: &id002
      - 0.2
      - 0
      - 0
      volume: 0.0016
      center_of_buoyancy: *id002
      added_inertia:
      - 0.00144
      - 0.00144
      - 0.00144
      linear_damping:
      - 8.0
      - 8.0
      - 8.0
      angular_damping:
      - 0.08
      - 0.08
      - 0.08
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: 0
      a: 0.4
      theta: 0
      d: 0
    link: &id009
      mass: 3.0
      inertia:
      - 0.0037500000000000007
      - 0.0037500000000000007
      - 0.0018750000000000004
      center_of_gravity: &id003
      - 0.02
      - 0
      - 0.1
      volume: 0.0012
      center_of_buoyancy: *id003
      added_inertia:
      - 0.0007500000000000002
      - 0.0007500000000000002
      - 0.0007500000000000002
      linear_damping:
      - 6.0
      - 6.0
      - 6.0
      angular_damping:
      - 0.06
      - 0.06
      - 0.06
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: -1.5707963267948966
      a: 0.05
      theta: 0
      d: 0.35
    link: &id010
      mass: 1.5
      inertia:
      - 0.0012
      - 0.0012
      - 0.0006
      center_of_gravity: &id004
      - 0
      - 0
      - -0.03
      volume: 0.0006
      center_of_buoyancy: *id004
      added_inertia:
      - 0.00023999999999999998
      - 0.00023999999999999998
      - 0.00023999999999999998
      linear_damping:
      - 3.0
      - 3.0
      - 3.0
      angular_damping:
      - 0.03
      - 0.03
      - 0.03
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: 1.5707963267948966
      a: 0
      theta: 0
      d: 0
    link: &id011
      mass: 1.0
      inertia:
      - 0.0008
      - 0.0008
      - 0.0004
      center_of_gravity: &id005
      - 0
      - 0
      - 0.02
      volume: 0.0004
      center_of_buoyancy: *id005
      added_inertia:
      - 0.00016
      - 0.00016
      - 0.00016
      linear_damping:
      - 2.0
      - 2.0
      - 2.0
      angular_damping:
      - 0.02
      - 0.02
      - 0.02
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: -1.5707963267948966
      a: 0
      theta: 0
      d: 0
    link: &id012
      mass: 0.6
      inertia:
      - 0.00048
      - 0.00048
      - 0.00024
      center_of_gravity: &id006
      - 0
      - 0
      - 0.04
      volume: 0.00023999999999999998
      center_of_buoyancy: *id006
      added_inertia:
      - 9.6e-05
      - 9.6e-05
      - 9.6e-05
      linear_damping:
      - 1.2
      - 1.2
      - 1.2
      angular_damping:
      - 0.012
      - 0.012
      - 0.012
    effort_limit: 200.0
  end_effector:
  - 0
  - 0
  - 0.12
- name: right
  attachment:
    position:
    - 0.6
    - 0.3
    - 0.25
    rpy:
    - 3.141592653589793
    - 0
    - 0
  joints:
  - type: revolute
    dh:
      alpha: 0
      a: 0
      theta: 0
      d: 0.12
    link: *id007
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: -1.5707963267948966
      a: 0.05
      theta: -1.5707963267948966
      d: 0
    link: *id008
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: 0
      a: 0.4
      theta: 0
      d: 0
    link: *id009
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: -1.5707963267948966
      a: 0.05
      theta: 0
      d: 0.35
    link: *id010
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: 1.5707963267948966
      a: 0
      theta: 0
      d: 0
    link: *id011
    effort_limit: 200.0
  - type: revolute
    dh:
      alpha: -1.5707963267948966
      a: 0
      theta: 0
      d: 0
    link: *id012
    effort_limit: 200.0
  end_effector:
  - 0
  - 0
  - 0.12
