# Engine parity with planar robots (robot_model.dynamics: planar, docs/ode_world.md): the
# one-body robots must step alike in process and in the ode_world process over DDS. A dense
# start, so robots push each other.
format_version: 1
name: parity_planar_robots
seed: 1
arena: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}
safety_zone: {x_m: 0.7, y_m: 0.4, radius_m: 0.3}
robot_model: {dynamics: planar}
robots:
  - {count: 3, first_id: 1, role: dog, region: {x_min_m: -1.05, x_max_m: -0.8, y_min_m: -0.8, y_max_m: 0.8}}
  - {count: 12, first_id: 11, role: sheep, region: {x_min_m: -0.5, x_max_m: 0.1, y_min_m: -0.4, y_max_m: 0.2}}
dogs:
  strategy: immune
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5}
sheep:
  model: paper
  perception: {detection_range_m: 0.5}
  control: {max_linear_mps: 0.35}
episode: {time_limit_s: 8, hold_time_s: 1.0}
