# The escape layer as it was opt-in until 2026-12-22: no progress alone starts it, without the
# test of having come back (escape_return_radius 0).
controller: {escape_return_radius: 0}
