# Engine parity: a third sheep joins at 2 s, a seeded Strömbom flock model, signal loss.
format_version: 1
name: parity_sheep_joins
seed: 1
arena: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}
safety_zone: {x_m: 0.5, y_m: 0.3, radius_m: 0.25}
robots:
  - {id: 1, role: dog, name: D1, pose: {x_m: -0.9, y_m: 0.0, yaw_rad: 0.0}}
  - {id: 2, role: dog, name: D2, pose: {x_m: -0.6, y_m: 0.6, yaw_rad: 0.0}}
  - {id: 11, role: sheep, name: S1, pose: {x_m: 0.0, y_m: -0.4, yaw_rad: 0.0}}
  - {id: 12, role: sheep, name: S2, pose: {x_m: -0.4, y_m: 0.2, yaw_rad: 0.0}}
  - {id: 13, role: sheep, name: S3, joins_later: true, pose: {x_m: -0.3, y_m: -0.6, yaw_rad: 0.0}}
dogs:
  strategy: immune
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5}
sheep:
  model: strombom
  perception: {detection_range_m: 0.5}
  control: {max_linear_mps: 0.35}
episode: {time_limit_s: 20, hold_time_s: 1.0, start_jitter_m: 0.1}
events:
  - {at_s: 2.0, action: spawn, robot: 13}
  - {at_s: 2.5, action: comm_loss, duration_s: 3.0, drop_rate: 0.5}
