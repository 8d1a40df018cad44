# One test file per source file, under tests/MODULE/. Labels: the module's name. Each binary links
# the module under test and only what its tests use (the renderer gives the calibration and
# vision tests their ground truth).
#
# CTest runs one process per test file (the suites it holds: TEST(Suite, ...)), not per test or per
# suite: starting a binary that links OpenCV's video I/O costs about 0.3 s of CPU (the dynamic
# linker binds some 250 libraries), which one process per suite paid about 80 times. Each entry's
# COST is its file's length, so that a fresh build, with no timings yet, starts the long files
# (the end-to-end runs of the apps) first. The suites are read from the sources at configure
# time; MODULE.every_test_in_a_suite fails if a test of the binary is in no file's filter (it runs
# the binary with all those filtered out: 0 tests). A file named *_slow_test.cpp is also labelled
# `slow`: the test presets leave it out of the suite that must stay under a minute, and
# scripts/test runs it on its own afterwards (preset release-slow).
function(smbc_add_test_suites target module)
  set(all)
  foreach(src IN LISTS ARGN)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
    file(STRINGS ${src} lines REGEX "^(TEST|TEST_F|TEST_P)\\([A-Za-z0-9_]+,")
    set(filter)
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[A-Z_]+\\(([A-Za-z0-9_]+),.*" "\\1" suite "${line}")
      # Parameterised suites are named PREFIX/Suite.Test/PARAM.
      list(APPEND filter ${suite}.* */${suite}.*)
    endforeach()
    list(REMOVE_DUPLICATES filter)
    if(NOT filter)
      continue()
    endif()
    list(APPEND all ${filter})
    get_filename_component(stem ${src} NAME_WE)
    string(REGEX REPLACE "_test$" "" stem "${stem}")
    list(JOIN filter ":" joined)
    file(STRINGS ${src} source_lines)
    list(LENGTH source_lines cost)
    add_test(NAME ${module}.${stem} COMMAND ${target} --gtest_filter=${joined})
    set(labels ${module})
    if(stem MATCHES "_slow$")
      list(APPEND labels slow)
    endif()
    set_tests_properties(${module}.${stem} PROPERTIES LABELS "${labels}" COST ${cost})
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
set(SMBC_TEST_LINKS_io smbc::io mosquitto nlohmann_json::nlohmann_json Threads::Threads)
set(SMBC_TEST_LINKS_apps smbc::sim smbc::io nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc opencv_videoio)
set(SMBC_TEST_LINKS_cli smbc_cli)
foreach(module core control calibration vision sim io apps cli)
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
    SMBC_EXE="$<TARGET_FILE:smbc>"
    SMBC_SANITIZED=$<BOOL:${SMBC_SANITIZE}>)
  smbc_add_test_suites(smbc_${module}_tests ${module} ${SMBC_TEST_SOURCES})
endforeach()
add_dependencies(smbc_apps_tests smbc)
add_subdirectory(install)

# The readers' mutation fuzzer (tests/fuzz/fuzz_readers.cpp): a short seeded run of every target
# here; bench/README.md has the long one.
add_executable(smbc_fuzz fuzz/fuzz_readers.cpp)
target_link_libraries(smbc_fuzz PRIVATE smbc_cli smbc_warnings)
if(SMBC_SANITIZE)
  set(SMBC_FUZZ_SLOW 30)  # s an input may take before it counts as slow: the sanitizers stall on a loaded machine
else()
  set(SMBC_FUZZ_SLOW 1)
endif()
add_test(NAME fuzz.readers COMMAND smbc_fuzz --source ${PROJECT_SOURCE_DIR} --iterations 1000 --seed 1
                                   --slow-seconds ${SMBC_FUZZ_SLOW})
set_tests_properties(fuzz.readers PROPERTIES LABELS fuzz COST 400)
