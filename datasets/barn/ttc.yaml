# The time-to-collision layer (control/time_to_collision.hpp, opt-in): steering by the moving obstacles' velocities.
controller:
  ttc: true
