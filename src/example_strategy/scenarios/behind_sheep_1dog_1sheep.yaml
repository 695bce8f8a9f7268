# The paper's 1 dog / 1 sheep scene (scenarios/paper_1dog_1sheep.yaml) herded by this package's
# strategy: the plugin is named under plugins, and its strategy is then picked by name like a
# built-in one. Run: experiment_runner run
#   install/example_strategy/share/example_strategy/scenarios/behind_sheep_1dog_1sheep.yaml
format_version: 1
name: behind_sheep_1dog_1sheep
description: "One dog with the example-behind plugin strategy herds one sheep"
seed: 1
plugins: [libexample_strategy.so]   # a path, or a file name found through LD_LIBRARY_PATH
arena: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}
safety_zone: {x_m: 0.5, y_m: 0.3, radius_m: 0.25}
robots:
  - {id: 1, role: dog, name: D1, pose: {x_m: -0.8, y_m: -0.5, yaw_rad: 0.0}}
  - {id: 11, role: sheep, name: S1, pose: {x_m: -0.2, y_m: -0.1, yaw_rad: 0.0}}
dogs:
  strategy: example-behind
  params:
    example-behind: {offset_m: 0.12}
  perception: {detection_range_m: 3.0}
  control: {max_linear_mps: 0.5}
sheep:
  model: paper
  perception: {detection_range_m: 0.5}
  control: {max_linear_mps: 0.35}
episode: {time_limit_s: 60, hold_time_s: 1.0}
