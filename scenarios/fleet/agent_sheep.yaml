# sheep_agent configuration for the physical 2 dogs / 1 sheep experiment through robot_bridge
# (the scenario's "sheep" section; docs/agents.md).
format_version: 1
seed: 1
sheep_model:
  name: paper
  params: {}
perception:
  detection_range_m: 0.5
control:
  max_linear_mps: 0.35
  max_angular_radps: 6.0
  default_dt_s: 0.02
  robot_radius_m: 0.0375
