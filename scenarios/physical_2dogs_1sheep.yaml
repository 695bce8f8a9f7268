# The physical experiment of Section 4.5 (Figs. 10-11): three MiroSot robots, two dogs and a
# sheep, on the 2.2 m x 1.8 m field; the centre circle (radius 0.25 m) is the safety zone.
# Random start poses per seed in the left half (dogs) and around the middle (sheep).
format_version: 1
name: physical_2dogs_1sheep
description: "Two dogs, one sheep, circular zone at the centre (paper Sec. 4.5)"
seed: 1
arena: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}
safety_zone: {x_m: 0.0, y_m: 0.0, radius_m: 0.25}
robot_model: {radius_m: 0.0375}
robots:
  - {id: 1, role: dog, name: D1, region: {x_min_m: -1.0, x_max_m: -0.6, y_min_m: -0.8, y_max_m: 0.8}}
  - {id: 2, role: dog, name: D2, region: {x_min_m: 0.6, x_max_m: 1.0, y_min_m: -0.8, y_max_m: 0.8}}
  - {id: 11, role: sheep, name: S1, region: {x_min_m: -0.6, x_max_m: 0.6, y_min_m: -0.8, y_max_m: 0.8}}
dogs:
  strategy: immune
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5}
sheep:
  model: paper
  perception: {detection_range_m: 0.5}
  control: {max_linear_mps: 0.35}
episode: {time_limit_s: 90, hold_time_s: 1.0}
