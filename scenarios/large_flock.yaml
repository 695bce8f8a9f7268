# Scale: 6 dogs and 50 sheep, random placement per seed; the zone is larger to hold the flock
# (50 robot footprints of 7.5 cm need ~0.3 m^2 at a loose packing).
format_version: 1
name: large_flock
description: "6 dogs herd 50 sheep"
seed: 1
arena: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}
safety_zone: {x_m: 0.65, y_m: 0.35, radius_m: 0.45}
robots:
  - {count: 6, first_id: 1, role: dog, name_prefix: D, region: {x_min_m: -1.05, x_max_m: -0.75, y_min_m: -0.85, y_max_m: 0.85}}
  - {count: 50, first_id: 101, role: sheep, name_prefix: S, region: {x_min_m: -0.6, x_max_m: 0.3, y_min_m: -0.8, y_max_m: 0.6}}
dogs:
  strategy: immune
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5}
sheep:
  model: paper
  perception: {detection_range_m: 0.5}
  control: {max_linear_mps: 0.35}
episode: {time_limit_s: 300, hold_time_s: 2.0}
