# Every layer (all.yaml), the escape without its return test (escape-no-return.yaml).
controller: {nearest_obstacle: true, d_far: 1.5, turn_min_scale: 0.2, escape_return_radius: 0}
