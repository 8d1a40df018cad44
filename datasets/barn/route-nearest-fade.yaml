# The route (route.yaml) with the nearest-obstacle filter, its cuts faded over 0.3 m (nearest-fade.yaml).
controller: {route: true, nearest_obstacle: true, nearest_fade: 0.3}
