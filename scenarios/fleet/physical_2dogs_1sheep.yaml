# The physical experiment of scenarios/physical_2dogs_1sheep.yaml (paper Sec. 4.5: two dogs,
# one sheep, circular zone at the centre) as a robot_bridge fleet: MiroSot micro-robots under an
# overhead camera with one radio link. The emulator section drives fleet_emulator (start poses
# drawn once from the scenario's regions). See docs/robot_bridge.md.
bridge:
  rate_hz: 50
arena:
  x_min_m: -1.1
  x_max_m: 1.1
  y_min_m: -0.9
  y_max_m: 0.9
  safety_zone: {x_m: 0.0, y_m: 0.0, radius_m: 0.25}
safety:
  command_timeout_s: 0.5
  stale_frames: 5
  geofence_margin_m: 0.04
udp:
  vision_bind: 127.0.0.1:10120
  radio_target: 127.0.0.1:10121
  camera_rate_hz: 50
robots:
  - id: 1
    role: dog
    transport: udp
    wheel_separation_m: 0.06
    limits: {max_linear_mps: 0.5, max_angular_radps: 8.0}
  - id: 2
    role: dog
    transport: udp
    wheel_separation_m: 0.06
    limits: {max_linear_mps: 0.5, max_angular_radps: 8.0}
  - id: 11
    role: sheep
    transport: udp
    wheel_separation_m: 0.06
    limits: {max_linear_mps: 0.35, max_angular_radps: 8.0}
emulator:
  noise_xy_m: 0.002
  noise_yaw_rad: 0.01
  latency_s: 0.01
  drop_probability: 0.02
  seed: 1
  start_poses:
    1: [-0.8, 0.3, 0.0]
    2: [0.8, -0.3, 3.14159]
    11: [0.4, 0.45, 0.0]
