# Robot-centric elevation grid and height-difference (edge) map (paper Section 3.2).
# The grid is axis-aligned in header.frame_id (odom): cell (i, j) covers
#   x in [origin.x + i*resolution, origin.x + (i+1)*resolution),  i = 0..rows-1
#   y in [origin.y + j*resolution, origin.y + (j+1)*resolution),  j = 0..cols-1
# and layers are stored row-major: value(i, j) = layer[i*cols + j]. NaN = unknown.
Header header                 # frame_id: odom; stamp: the newest cloud fused into the map
float64 resolution            # cell edge [m] (default 0.02)
uint32 rows                   # cells along x (default 100)
uint32 cols                   # cells along y (default 50)
geometry_msgs/Point origin    # lower corner (min x, min y) of cell (0, 0) [m]; origin.z unused
geometry_msgs/Point robot     # base_link position the window was centred on [m]
float32[] elevation           # terrain height [m] in header.frame_id, NaN unknown
float32[] edge                # height difference to the neighbourhood [m] (>= 0), NaN unknown
