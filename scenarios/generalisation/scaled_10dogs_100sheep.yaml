# Scaled series, 10 dogs / 100 sheep (issue 27 item 2, docs/scenarios.md "Scaled cells"): the
# generalisation suite's random layout (dogs, sheep and zone anywhere per seed) with the arena and
# the zone grown with the flock. Zone radius 0.85 m: 100 footprints of 7.5 cm fill 24.8 % of it
# (<= 25 %). Arena 9.5 m x 7.8 m (the MiroSot field's 11:9): 1.40 sheep per m2 outside the
# zone's clearance, as 3/5 has (1.40). Dogs see the whole arena (diagonal 12.3 m), as on
# the MiroSot field. Planar robots: wheeled ones cost 2.4x the CPU at this size (docs/scenarios.md).
# Time limit 720 s: 3/5's 120 s times the larger of the arena's width ratio (x 4.3) and
# the sheep per dog ratio (x 6.0: a dog's tour through its share of a flock of 3/5's
# density grows with its number of sheep; docs/scenarios.md).
format_version: 1
name: scaled_10dogs_100sheep
description: "10 dog(s), 100 sheep, random dogs, sheep and zone per seed, arena and zone scaled with the flock"
seed: 1
arena: {x_min_m: -4.75, x_max_m: 4.75, y_min_m: -3.9, y_max_m: 3.9}
safety_zone:
  radius_m: 0.85
  region: {x_min_m: -3.85, x_max_m: 3.85, y_min_m: -3.00, y_max_m: 3.00}
placement: {dog_sheep_separation_m: 0.3, sheep_zone_clearance_m: 0.1, wall_clearance_m: 0.01}
robots:
  - {count: 10, first_id: 1, role: dog, name_prefix: D, region: {x_min_m: -4.75, x_max_m: 4.75, y_min_m: -3.9, y_max_m: 3.9}}
  - {count: 100, first_id: 1001, role: sheep, name_prefix: S, region: {x_min_m: -4.75, x_max_m: 4.75, y_min_m: -3.9, y_max_m: 3.9}}
robot_model: {dynamics: planar}
dogs:
  strategy: immune
  perception: {detection_range_m: 12.5}
  control: {max_linear_mps: 0.5, max_angular_radps: 6.0}
sheep:
  model: paper
  params: {paper: {flee_radius_m: 0.35}}   # a dog nearer than this is fled from
  perception: {detection_range_m: 0.5}      # how far a sheep sees at all (>= the flee radius)
  control: {max_linear_mps: 0.35, max_angular_radps: 6.0}
clock: {physics_rate_hz: 200, control_rate_hz: 50}
episode: {time_limit_s: 720, hold_time_s: 2.0}
