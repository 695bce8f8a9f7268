# Scale: 10 dogs and 1000 paper sheep, random placement per seed, planar robots (issue 32's
# in-process target: robot x real-time per core with immune_plus dogs). As dense as
# flock_10dogs_500sheep (1000 footprints of 7.5 cm in 4.9 m x 4.9 m, twice its 3 m x 4 m), on
# an 8.5 m x 7 m field, the zone's area doubled too. docs/performance.md "In-process cells".
format_version: 1
name: flock_10dogs_1000sheep
description: "10 dogs herd 1000 sheep, planar robots (scale benchmark)"
seed: 1
arena: {x_min_m: -4.25, x_max_m: 4.25, y_min_m: -3.5, y_max_m: 3.5}
safety_zone: {x_m: 2.8, y_m: 2.0, radius_m: 1.27}
robots:
  - {count: 10, first_id: 1, role: dog, name_prefix: D, region: {x_min_m: -4.2, x_max_m: -3.85, y_min_m: -3.4, y_max_m: 3.4}}
  - {count: 1000, first_id: 1001, role: sheep, name_prefix: S, region: {x_min_m: -3.5, x_max_m: 1.4, y_min_m: -3.3, y_max_m: 1.6}}
robot_model: {dynamics: planar}
dogs:
  strategy: immune
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5}
sheep:
  model: paper
  perception: {detection_range_m: 0.5}
  control: {max_linear_mps: 0.35}
episode: {time_limit_s: 20, hold_time_s: 2.0}
