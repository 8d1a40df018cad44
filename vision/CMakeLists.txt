# smbc::vision: frames to observations (tag detection; later: floor poses, obstacle segmentation,
# obstacle grid, virtual range sensors, tracking).
file(GLOB SMBC_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smbc_vision ${SMBC_VISION_SOURCES})
add_library(smbc::vision ALIAS smbc_vision)
target_include_directories(smbc_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smbc_vision PUBLIC smbc::calibration opencv_core PRIVATE opencv_imgproc smbc::apriltag smbc_warnings)
