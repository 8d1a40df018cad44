# nearest.yaml and escape.yaml.
controller: {nearest_obstacle: true, escape: true}
