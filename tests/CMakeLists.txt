# One test file per source file, under tests/MODULE/. Labels: the module's name.
include(GoogleTest)
foreach(module core control calibration vision sim apps)
  file(GLOB SMBC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT SMBC_TEST_SOURCES)
    continue()
  endif()
  add_executable(smbc_${module}_tests ${SMBC_TEST_SOURCES})
  target_link_libraries(smbc_${module}_tests PRIVATE smbc::sim smbc::vision smbc::calibration smbc::control
                        opencv_imgcodecs opencv_videoio GTest::gtest_main smbc_warnings)
  target_include_directories(smbc_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(smbc_${module}_tests PRIVATE
    SMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SMBC_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SMBC_EXE="$<TARGET_FILE:smbc>")
  gtest_discover_tests(smbc_${module}_tests PROPERTIES LABELS ${module} DISCOVERY_TIMEOUT 60)
endforeach()
