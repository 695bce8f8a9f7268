# ROS 2's rosgraph_msgs/msg/Clock: what a node with use_sim_time reads from /clock.
builtin_interfaces/Time clock
