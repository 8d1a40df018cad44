# smbc::vision: frames to observations (later: poses on the floor at tag height, obstacle
# segmentation, obstacle grid, virtual range sensors, tracking). The one AprilTag detector sits in
# calibration, beside the tag families, because calibration uses it too; until the pipeline lands,
# smbc::vision is an interface target that brings calibration (detector, camera model) along.
file(GLOB SMBC_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(SMBC_VISION_SOURCES)
  smbc_add_module(vision PUBLIC smbc::calibration opencv_core PRIVATE opencv_imgproc)
else()
  add_library(smbc_vision INTERFACE)
  target_link_libraries(smbc_vision INTERFACE smbc::calibration)
  add_library(smbc::vision ALIAS smbc_vision)
  smbc_install_library(smbc_vision vision)  # exported as smbc::vision
endif()
