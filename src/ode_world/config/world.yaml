# Default world: MiroSot middle-league field, shipped robot model. Every key is optional;
# the values here are the defaults (see docs/ode_world.md).
physics:
  rate_hz: 1000          # physics steps per simulated second
  control_rate_hz: 50    # control ticks (WorldState / VelocityCommand) per simulated second
  solver: exact          # exact (dWorldStep) or quick (dWorldQuickStep)
  solver_iterations: 10  # dWorldQuickStep iterations, quick only
  gravity_mps2: 9.81
  seed: 1                # ODE RNG seed, used by the quick solver only
  auto_disable: true     # resting robots leave the step until a command or a hit wakes them
  auto_disable_time_s: 0.25
  exact_island_max_robots: 2  # bigger islands (piles) use QuickStep: exact cost is cubic
  robot_dynamics: wheeled     # wheeled (URDF wheels on the floor) or planar (one body per robot)
contact:
  wheel_mu: 1.0
  caster_mu: 0.0
  body_mu: 0.3
  floor_mu: 1.0
  wall_mu: 0.3
  stiffness_npm: 50000.0
  damping_nspm: 100.0
  max_contacts: 4
drive:
  command_timeout_s: 0.5
  reject_factor: 1.5
arena:
  x_min_m: -1.1
  x_max_m: 1.1
  y_min_m: -0.9
  y_max_m: 0.9
  wall_height_m: 0.05
  wall_thickness_m: 0.025
  corner_triangle_m: 0.07
  safety_zone: {x_m: 0.8, y_m: 0.0, radius_m: 0.25}
  obstacles: []
robots:
  default_model: mirosot
  models:
    mirosot:
      urdf: ../urdf/mirosot_robot.urdf
