# The paper's basic case (Section 4.2): one dog drives one sheep into the safety zone with the
# potential field and its banded fixed force field.
format_version: 1
name: paper_1dog_1sheep
description: "One dog herds one sheep (paper Sec. 4.2)"
seed: 1
arena: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}
safety_zone: {x_m: 0.5, y_m: 0.3, radius_m: 0.25}
robots:
  - {id: 1, role: dog, name: D1, pose: {x_m: -0.8, y_m: -0.5, yaw_rad: 0.0}}
  - {id: 11, role: sheep, name: S1, pose: {x_m: -0.2, y_m: -0.1, yaw_rad: 0.0}}
dogs:
  strategy: immune
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5}
sheep:
  model: paper
  perception: {detection_range_m: 0.5}
  control: {max_linear_mps: 0.35}
episode: {time_limit_s: 60, hold_time_s: 1.0}
