# smc without the nearest-obstacle filter (on by default since 2026-12-24): eq. 9 sums every hit, as
# the default did until then.
controller: {nearest_obstacle: false}
