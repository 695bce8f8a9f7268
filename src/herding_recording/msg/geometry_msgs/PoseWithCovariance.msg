Pose pose
float64[36] covariance   # row-major 6x6 (x, y, z, rotation about x, y, z)
