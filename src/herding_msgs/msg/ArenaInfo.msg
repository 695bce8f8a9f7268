# The arena, latched (reliable, transient-local).
float64 x_min        # m
float64 x_max        # m
float64 y_min        # m
float64 y_max        # m
Wall[] walls         # inner faces, closed counter-clockwise polygon
Circle safety_zone
Circle[] obstacles   # upright cylinders
