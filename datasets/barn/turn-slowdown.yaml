# v_ref slowed with the heading error: down to 0.2 of v_max at 90 degrees.
controller: {turn_min_scale: 0.2}
