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
comm:
  # Real time (robot_bridge publishes a WorldState every 20 ms whatever the agents do): the
  # lockstep wait for a peer's previous-tick signal must end before the next tick arrives.
  # With the default 0.05 s the two dogs can keep waiting for each other's skipped ticks (the
  # wait restarts with every newer WorldState), answer almost nothing and let the robots brake.
  peer_wait_timeout_s: 0.008
