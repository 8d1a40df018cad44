# smbc::vision: frames to observations (tag detection; later: floor poses, obstacle segmentation,
# obstacle grid, virtual range sensors, tracking).
file(GLOB SMBC_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smbc_vision ${SMBC_VISION_SOURCES})
add_library(smbc::vision ALIAS smbc_vision)
target_include_directories(smbc_vision PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)  # include/smbc/vision/
target_compile_features(smbc_vision PUBLIC cxx_std_20)
target_link_libraries(smbc_vision PUBLIC smbc::calibration opencv_core PRIVATE opencv_imgproc smbc::apriltag $<BUILD_INTERFACE:smbc_warnings>)
smbc_install_library(smbc_vision vision)  # exported as smbc::vision
