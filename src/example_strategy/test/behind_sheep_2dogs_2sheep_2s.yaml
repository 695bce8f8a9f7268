# Two dogs with the example-behind plugin strategy and two sheep, all drawn per seed with the
# safety zone, in episodes too short (2 s) to herd: every one ends at its time limit. Run by
# ReusedPluginWorkers (test_reused_plugin_workers.cpp) on reused and on fresh processes.
format_version: 1
name: behind_sheep_2dogs_2sheep_2s
description: "2 example-behind dogs, 2 sheep, drawn per seed, 2 s time limit"
seed: 1
plugins: [libexample_strategy.so]   # found through LD_LIBRARY_PATH (the test sets it)
arena: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}
safety_zone:
  radius_m: 0.25
  region: {x_min_m: -0.8, x_max_m: 0.8, y_min_m: -0.6, y_max_m: 0.6}
placement: {dog_sheep_separation_m: 0.3, sheep_zone_clearance_m: 0.3, wall_clearance_m: 0.01}
robots:
  - {count: 2, first_id: 1, role: dog, name_prefix: D, region: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}}
  - {count: 2, first_id: 101, role: sheep, name_prefix: S, region: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}}
dogs:
  strategy: example-behind
  params:
    example-behind: {offset_m: 0.12}
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5, max_angular_radps: 6.0}
sheep:
  model: paper
  params: {paper: {flee_radius_m: 0.35}}
  perception: {detection_range_m: 0.5}
  control: {max_linear_mps: 0.35, max_angular_radps: 6.0}
clock: {physics_rate_hz: 200, control_rate_hz: 50}
episode: {time_limit_s: 2, hold_time_s: 1.0}
