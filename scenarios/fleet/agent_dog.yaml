# dog_agent configuration for the physical 2 dogs / 1 sheep experiment through robot_bridge
# (the scenario's "dogs" section; docs/agents.md).
format_version: 1
seed: 1
strategy:
  name: immune
  params: {}
perception:
  detection_range_m: 3.0
control:
  max_linear_mps: 0.5
  max_angular_radps: 6.0
  default_dt_s: 0.02
  robot_radius_m: 0.0375
