# Every opt-in layer over the default: nearness.yaml, turn-slowdown.yaml and route.yaml.
controller: {d_far: 1.5, turn_min_scale: 0.2, route: true}
