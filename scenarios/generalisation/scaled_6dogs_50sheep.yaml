# Scaled series, 6 dogs / 50 sheep (issue 27 item 2, docs/scenarios.md "Scaled cells"): the
# generalisation suite's random layout (dogs, sheep and zone anywhere per seed) with the arena and
# the zone grown with the flock. Zone radius 0.6 m: 50 footprints of 7.5 cm fill 24.9 % of it
# (<= 25 %). Arena 6.8 m x 5.5 m (the MiroSot field's 11:9): 1.39 sheep per m2 outside the
# zone's clearance, as 3/5 has (1.40). Dogs see the whole arena (diagonal 8.7 m), as on
# the MiroSot field. Planar robots: wheeled ones cost 2.4x the CPU at this size (docs/scenarios.md).
# Time limit 600 s: 3/5's 120 s times the larger of the arena's width ratio (x 3.1) and
# the sheep per dog ratio (x 5.0: a dog's tour through its share of a flock of 3/5's
# density grows with its number of sheep; docs/scenarios.md).
format_version: 1
name: scaled_6dogs_50sheep
description: "6 dog(s), 50 sheep, random dogs, sheep and zone per seed, arena and zone scaled with the flock"
seed: 1
arena: {x_min_m: -3.4, x_max_m: 3.4, y_min_m: -2.75, y_max_m: 2.75}
safety_zone:
  radius_m: 0.6
  region: {x_min_m: -2.75, x_max_m: 2.75, y_min_m: -2.10, y_max_m: 2.10}
placement: {dog_sheep_separation_m: 0.3, sheep_zone_clearance_m: 0.1, wall_clearance_m: 0.01}
robots:
  - {count: 6, first_id: 1, role: dog, name_prefix: D, region: {x_min_m: -3.4, x_max_m: 3.4, y_min_m: -2.75, y_max_m: 2.75}}
  - {count: 50, first_id: 1001, role: sheep, name_prefix: S, region: {x_min_m: -3.4, x_max_m: 3.4, y_min_m: -2.75, y_max_m: 2.75}}
robot_model: {dynamics: planar}
dogs:
  strategy: immune
  perception: {detection_range_m: 9.0}
  control: {max_linear_mps: 0.5, max_angular_radps: 6.0}
sheep:
  model: paper
  params: {paper: {flee_radius_m: 0.35}}   # a dog nearer than this is fled from
  perception: {detection_range_m: 0.5}      # how far a sheep sees at all (>= the flee radius)
  control: {max_linear_mps: 0.35, max_angular_radps: 6.0}
clock: {physics_rate_hz: 200, control_rate_hz: 50}
episode: {time_limit_s: 600, hold_time_s: 2.0}
