# The world's state at control tick `tick`.
uint64 tick
builtin_interfaces/Time stamp    # sim time of this tick
uint32 session_id                # new on each world start
RobotState[] robots
