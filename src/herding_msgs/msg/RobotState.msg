# One robot in the world frame (REP-103: x forward, y left, yaw counter-clockwise from +x).
uint8 ROLE_DOG=0
uint8 ROLE_SHEEP=1
uint32 robot_id
uint8 role                  # ROLE_*
float64 x                   # m
float64 y                   # m
float64 yaw                 # rad, (-pi, pi]
float64 linear_velocity     # m/s along the robot's x axis
float64 angular_velocity    # rad/s about z
bool alive                  # false: failed, lost or despawned; stays an obstacle
