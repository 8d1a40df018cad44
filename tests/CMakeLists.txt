# One test file per source file, under tests/MODULE/. Labels: the module's name. Each binary links
# the module under test and only what its tests use (the renderer gives the calibration and
# vision tests their ground truth).
#
# CTest runs one process per test suite (TEST(Suite, ...)), not per test: starting a binary that
# links OpenCV's codecs costs about 0.2 s, which one process per test paid 285 times. The suites are
# read from the sources at configure time; MODULE.every_test_in_a_suite fails if a test of the
# binary is in no suite's filter (it runs the binary with all suites filtered out: 0 tests).
function(smbc_add_test_suites target module)
  set(suites)
  foreach(src IN LISTS ARGN)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
    file(STRINGS ${src} lines REGEX "^(TEST|TEST_F|TEST_P)\\([A-Za-z0-9_]+,")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[A-Z_]+\\(([A-Za-z0-9_]+),.*" "\\1" suite "${line}")
      list(APPEND suites ${suite})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES suites)
  set(all)
  foreach(suite IN LISTS suites)
    # Parameterised suites are named PREFIX/Suite.Test/PARAM.
    add_test(NAME ${module}.${suite} COMMAND ${target} --gtest_filter=${suite}.*:*/${suite}.*)
    set_tests_properties(${module}.${suite} PROPERTIES LABELS ${module})
    list(APPEND all ${suite}.* */${suite}.*)
  endforeach()
  list(JOIN all ":" all)
  add_test(NAME ${module}.every_test_in_a_suite COMMAND ${target} --gtest_filter=-${all})
  set_tests_properties(${module}.every_test_in_a_suite PROPERTIES LABELS ${module}
                       PASS_REGULAR_EXPRESSION "\\[==========\\] 0 tests from 0 test suites ran")
endfunction()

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
  smbc_add_test_suites(smbc_${module}_tests ${module} ${SMBC_TEST_SOURCES})
endforeach()
add_dependencies(smbc_apps_tests smbc)
add_subdirectory(install)
