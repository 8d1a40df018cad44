# The nearest-obstacle filter (on by default) with hard cuts instead of its 0.3 m fades: eq. 9 over the
# nearest obstacle only (and whatever is within d_safe); a door's posts are two obstacles.
controller: {nearest_fade: 0}
