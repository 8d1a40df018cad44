# The body never above v_max: the motion controller saturates its forward speed at v_max (README, "Results").
controller: {speed_cap: true}
