# smbc::calibration: the camera model, calibration files, AprilTag families (later: calibration
# procedures).

# libapriltag (Debian's libapriltag-dev ships no CMake config and a pkg-config file without the
# include folder its headers need).
find_path(APRILTAG_INCLUDE_DIR apriltag.h PATH_SUFFIXES apriltag REQUIRED)
find_library(APRILTAG_LIBRARY apriltag REQUIRED)
find_library(APRILTAG_UTILS_LIBRARY apriltag-utils REQUIRED)  # image_u8_*, zarray_* in Debian's split
add_library(smbc_apriltag INTERFACE)
add_library(smbc::apriltag ALIAS smbc_apriltag)
# Linked PRIVATE, so the static libraries export it as $<LINK_ONLY:smbc::apriltag>: it is in the
# export set with its paths BUILD_INTERFACE-only, and smbcConfig.cmake finds the libraries again
# on the consumer's machine (cmake/smbcConfig.cmake.in).
target_include_directories(smbc_apriltag SYSTEM INTERFACE $<BUILD_INTERFACE:${APRILTAG_INCLUDE_DIR}>)
target_link_libraries(smbc_apriltag INTERFACE $<BUILD_INTERFACE:${APRILTAG_LIBRARY}> $<BUILD_INTERFACE:${APRILTAG_UTILS_LIBRARY}>)
smbc_install_library(smbc_apriltag apriltag)  # exported as smbc::apriltag (no files)

# Public headers use Eigen and cv::Mat / cv::Size (intrinsics.hpp); the rest is private.
smbc_add_module(calibration PUBLIC smbc::core Eigen3::Eigen opencv_core
                PRIVATE opencv_calib3d opencv_aruco opencv_imgproc yaml-cpp smbc::apriltag)
