# smbc::control: the paper's controller. core and Eigen only: no OpenCV, no I/O.
smbc_add_module(control PUBLIC smbc::core Eigen3::Eigen)
