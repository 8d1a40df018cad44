# smc without the escape layer (control/escape.hpp, on by default since 2026-12-22).
controller: {escape: false}
