# The escape ends only once 0.2 m closer to the goal than where it began (the default until 2026-12-24).
controller: {escape_leave_progress: 0.2}
