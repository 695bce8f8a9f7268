Twist twist
float64[36] covariance   # row-major 6x6
