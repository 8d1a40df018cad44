# OA's distance-addition claim released for an obstacle further behind than its target angle (0 dead behind).
controller: {oa_release_behind: true}
