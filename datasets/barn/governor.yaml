# The speed governor: the wheel command's forward speed capped so the robot can stop within the
# free distance along its arc.
controller: {speed_governor: true}
