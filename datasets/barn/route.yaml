# The obstacle memory and its route (control/route.hpp): DTG, the ttc layer and OA's dead-ahead side
# steer to a waypoint on the shortest path over what the robot has seen.
controller: {route: true}
