# smc without the speed governor (on by default since 2026-12-22): the stack as it was before it.
controller: {speed_governor: false}
