# Scaled series, 20 dogs / 300 sheep (issue 27 item 2, docs/scenarios.md "Scaled cells"): the
# generalisation suite's random layout (dogs, sheep and zone anywhere per seed) with the arena and
# the zone grown with the flock. Zone radius 1.47 m: 300 footprints of 7.5 cm fill 24.9 % of it
# (<= 25 %). Arena 16.5 m x 13.5 m (the MiroSot field's 11:9): 1.40 sheep per m2 outside the
# zone's clearance, as 3/5 has (1.40). Dogs see the whole arena (diagonal 21.3 m), as on
# the MiroSot field. Planar robots: wheeled ones cost 2.4x the CPU at this size (docs/scenarios.md).
# Time limit 1080 s: 3/5's 120 s times the larger of the arena's width ratio (x 7.5) and
# the sheep per dog ratio (x 9.0: a dog's tour through its share of a flock of 3/5's
# density grows with its number of sheep; docs/scenarios.md).
format_version: 1
name: scaled_20dogs_300sheep
description: "20 dog(s), 300 sheep, random dogs, sheep and zone per seed, arena and zone scaled with the flock"
seed: 1
arena: {x_min_m: -8.25, x_max_m: 8.25, y_min_m: -6.75, y_max_m: 6.75}
safety_zone:
  radius_m: 1.47
  region: {x_min_m: -6.73, x_max_m: 6.73, y_min_m: -5.23, y_max_m: 5.23}
placement: {dog_sheep_separation_m: 0.3, sheep_zone_clearance_m: 0.1, wall_clearance_m: 0.01}
robots:
  - {count: 20, first_id: 1, role: dog, name_prefix: D, region: {x_min_m: -8.25, x_max_m: 8.25, y_min_m: -6.75, y_max_m: 6.75}}
  - {count: 300, first_id: 1001, role: sheep, name_prefix: S, region: {x_min_m: -8.25, x_max_m: 8.25, y_min_m: -6.75, y_max_m: 6.75}}
robot_model: {dynamics: planar}
dogs:
  strategy: immune
  perception: {detection_range_m: 21.5}
  control: {max_linear_mps: 0.5, max_angular_radps: 6.0}
sheep:
  model: paper
  params: {paper: {flee_radius_m: 0.35}}   # a dog nearer than this is fled from
  perception: {detection_range_m: 0.5}      # how far a sheep sees at all (>= the flee radius)
  control: {max_linear_mps: 0.35, max_angular_radps: 6.0}
clock: {physics_rate_hz: 200, control_rate_hz: 50}
episode: {time_limit_s: 1080, hold_time_s: 2.0}
