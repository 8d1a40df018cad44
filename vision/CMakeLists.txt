# smbc::vision: frames to observations: robot poses from tags on the plane at tag height, obstacle
# segmentation, the obstacle grid, virtual range scans, per-robot tracking, regions of interest,
# and the pipeline that ties them to the controller. The one AprilTag detector and the camera model
# sit in calibration, which calibration's own procedures also use.
smbc_add_module(vision PUBLIC smbc::core smbc::control smbc::calibration opencv_core PRIVATE opencv_imgproc)
