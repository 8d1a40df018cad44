# Eq. 9 over the nearest obstacle only (and whatever is within d_safe): a door's posts are two obstacles.
controller: {nearest_obstacle: true}
