# A face of the arena boundary that robots touch (not the wall's centreline): the segment from
# (x1, y1) to (x2, y2) has the field on its left and the wall's solid on its right. ArenaInfo
# lists them as a closed counter-clockwise polygon (sides and corner-triangle hypotenuses).
float64 x1           # m, segment start
float64 y1           # m
float64 x2           # m, segment end
float64 y2           # m
float64 thickness    # m, depth of the solid behind the face
float64 height       # m
