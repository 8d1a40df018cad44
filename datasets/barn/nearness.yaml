# OA claim faded with distance: full up to d_safe (0.4 m at the headline radius), none from 1.5 m.
controller: {d_far: 1.5}
