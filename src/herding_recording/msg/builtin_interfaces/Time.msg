# ROS 2's builtin_interfaces/msg/Time as it is on the wire.
int32 sec        # s since the clock's epoch (sim time: the episode start)
uint32 nanosec   # [0, 1e9)
