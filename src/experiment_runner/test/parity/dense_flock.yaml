# Engine parity of a dense flock (issue 32): 210 robots, so the bus heartbeats every 100 ms
# (dds_heartbeat.hpp) and a 9 kB WorldState goes to 12 readers a tick. Planar robots, packed
# as in flock_10dogs_500sheep.yaml, 3 s.
format_version: 1
name: parity_dense_flock
seed: 1
arena: {x_min_m: -2.0, x_max_m: 2.0, y_min_m: -1.6, y_max_m: 1.6}
safety_zone: {x_m: 1.3, y_m: 0.8, radius_m: 0.6}
robot_model: {dynamics: planar}
robots:
  - {count: 10, first_id: 1, role: dog, region: {x_min_m: -1.95, x_max_m: -1.7, y_min_m: -1.5, y_max_m: 1.5}}
  - {count: 200, first_id: 1001, role: sheep, region: {x_min_m: -1.4, x_max_m: 0.5, y_min_m: -1.4, y_max_m: 1.0}}
dogs:
  strategy: immune_plus
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5}
sheep:
  model: paper
  perception: {detection_range_m: 0.5}
  control: {max_linear_mps: 0.35}
episode: {time_limit_s: 3, hold_time_s: 1.0}
