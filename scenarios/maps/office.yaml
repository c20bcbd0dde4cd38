# A ROS map_server map (drawn for this repository): a 12 m x 7 m office at 0.25 m per pixel.
# Black (0) walls, map_saver's free grey (254) and unknown grey (205, outside and one patch inside).
image: office.pgm
mode: trinary
resolution: 0.25
origin: [-6.0, -3.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
