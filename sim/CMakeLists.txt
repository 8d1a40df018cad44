# smbc::sim: the world, plants, exact range sensing, collisions, scenarios.
smbc_add_module(sim PUBLIC smbc::core smbc::control smbc::calibration opencv_core
                PRIVATE opencv_imgproc opencv_imgcodecs yaml-cpp Threads::Threads)
