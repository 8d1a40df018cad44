# smc without the time-to-collision layer (control/time_to_collision.hpp, on by default since 2026-12-22).
controller: {ttc: false}
