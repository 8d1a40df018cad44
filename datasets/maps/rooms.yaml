# ROS map_server map: two rooms joined by a 0.8 m door (6 m x 4 m at 5 cm per cell).
image: rooms.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
