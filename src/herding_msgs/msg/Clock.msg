# Sim time (the layout of rosgraph_msgs/Clock).
builtin_interfaces/Time clock
