# One test file per source file, under tests/MODULE/. Labels: the module's name. Each binary links
# the module under test and only what its tests use (the renderer gives the calibration and
# vision tests their ground truth).
include(GoogleTest)
set(SMBC_TEST_LINKS_core smbc::core)
set(SMBC_TEST_LINKS_control smbc::control)
set(SMBC_TEST_LINKS_calibration smbc::calibration smbc::sim opencv_imgcodecs opencv_imgproc opencv_calib3d opencv_videoio)
set(SMBC_TEST_LINKS_vision smbc::vision smbc::sim opencv_imgcodecs opencv_videoio)
set(SMBC_TEST_LINKS_sim smbc::sim opencv_imgcodecs opencv_imgproc)
set(SMBC_TEST_LINKS_apps smbc::sim nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc opencv_videoio)
foreach(module core control calibration vision sim apps)
  file(GLOB SMBC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT SMBC_TEST_SOURCES)
    continue()
  endif()
  add_executable(smbc_${module}_tests ${SMBC_TEST_SOURCES})
  target_link_libraries(smbc_${module}_tests PRIVATE ${SMBC_TEST_LINKS_${module}} GTest::gtest_main smbc_warnings)
  target_include_directories(smbc_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(smbc_${module}_tests PRIVATE
    SMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SMBC_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SMBC_EXE="$<TARGET_FILE:smbc>")
  gtest_discover_tests(smbc_${module}_tests PROPERTIES LABELS ${module} DISCOVERY_TIMEOUT 60)
endforeach()
add_dependencies(smbc_apps_tests smbc)
add_subdirectory(install)
