float64 x1           # m
float64 y1           # m
float64 x2           # m
float64 y2           # m
float64 thickness    # m
float64 height       # m
