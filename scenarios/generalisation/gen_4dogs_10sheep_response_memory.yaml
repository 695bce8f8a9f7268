# Learning-curve study of the response memory (docs/results.md, "A memory that learns"):
# gen_4dogs_10sheep.yaml with immune_plus's response memory on (docs/immune_model.md 11.6).
# Generalisation suite, 4 dogs / 10 sheep (issue 15, docs/results.md): every seed draws the dogs,
# the sheep and the safety zone anywhere in the MiroSot field (the zone whole, 5 cm from the
# walls; sheep 10 cm clear of it; no dog within 0.3 m of a sheep, the paper sheep's flee radius
# being 0.35 m). Time limit 180 s.
format_version: 1
name: gen_4dogs_10sheep_response_memory
description: "4 dog(s), 10 sheep, random dogs, sheep and zone per seed"
seed: 1
arena: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}
safety_zone:
  radius_m: 0.3
  region: {x_min_m: -0.75, x_max_m: 0.75, y_min_m: -0.55, y_max_m: 0.55}
placement: {dog_sheep_separation_m: 0.3, sheep_zone_clearance_m: 0.1, wall_clearance_m: 0.01}
robots:
  - {count: 4, first_id: 1, role: dog, name_prefix: D, region: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}}
  - {count: 10, first_id: 101, role: sheep, name_prefix: S, region: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}}
dogs:
  strategy: immune_plus
  params:
    immune_plus: {response_memory: true}
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5, max_angular_radps: 6.0}
sheep:
  model: paper
  params: {paper: {flee_radius_m: 0.35}}   # a dog nearer than this is fled from
  perception: {detection_range_m: 0.5}      # how far a sheep sees at all (>= the flee radius)
  control: {max_linear_mps: 0.35, max_angular_radps: 6.0}
clock: {physics_rate_hz: 200, control_rate_hz: 50}
episode: {time_limit_s: 180, hold_time_s: 1.0}
