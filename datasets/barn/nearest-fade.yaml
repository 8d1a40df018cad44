# nearest.yaml with its cuts as linear fades over 0.3 m: F_obs continuous in the ranges.
controller: {nearest_obstacle: true, nearest_fade: 0.3}
