# Both layers: nearness.yaml and turn-slowdown.yaml.
controller: {d_far: 1.5, turn_min_scale: 0.2}
