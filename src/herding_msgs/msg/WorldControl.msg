# A change of the world's population, applied before the world steps `tick`.
uint8 SPAWN=0
uint8 DESPAWN=1
uint8 FAIL=2
uint8 REVIVE=3
uint8 START=4      # begin: a world told to wait for it publishes tick 0 only then
uint8 RECORDED=5   # the runner has tick 0: a lockstep world that got START steps past it only then
uint64 tick
uint8 action       # one of the constants above
uint32 robot_id
uint8 role         # RobotState ROLE_* (SPAWN only)
float64 x          # m (SPAWN only)
float64 y          # m
float64 yaw        # rad
