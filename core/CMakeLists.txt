# smbc::core: what every module needs once (angles, the input error, the YAML reader, atomic
# output files, number formatting, enum name tables, the occupancy grid and its ray caster, the
# range sensor's ray layout). Eigen and yaml-cpp only.
smbc_add_module(core PUBLIC Eigen3::Eigen yaml-cpp)
