# The escape ends wherever the robot is closer to the goal than where it began, with a free path toward it.
controller: {escape_leave_progress: 0}
