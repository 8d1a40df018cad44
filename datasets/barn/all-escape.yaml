# Every layer: all.yaml and escape.yaml.
controller: {nearest_obstacle: true, d_far: 1.5, turn_min_scale: 0.2, escape: true}
