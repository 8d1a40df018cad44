# The obstacle memory and its route (control/route.hpp): DTG and the ttc layer steer to a waypoint on the
# shortest path over what the robot has seen.
controller: {route: true}
