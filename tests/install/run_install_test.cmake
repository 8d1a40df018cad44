# cmake -P script behind the `install.find_package` test (tests/install/CMakeLists.txt):
#   1. cmake --install BUILD_DIR --prefix PREFIX, component by component (smbc_Development:
#      libraries, headers, package files; smbc_Runtime: bin/smbc), into a prefix emptied first;
#   2. configures consumer/ in CONSUMER_BINARY_DIR (from scratch) with -DCMAKE_PREFIX_PATH=PREFIX
#      and the build's compiler, configuration and sanitizer flags; checks what find_package(smbc)
#      gave its target (usage/*.txt);
#   3. builds it (-j2), runs it and checks its output; runs PREFIX/bin/smbc --version.
# Any failing step fails the test.
cmake_minimum_required(VERSION 3.25)

foreach(var BUILD_DIR PREFIX CONSUMER_SOURCE_DIR CONSUMER_BINARY_DIR GENERATOR CXX_COMPILER VERSION
            INSTALL_BINDIR INSTALL_INCLUDEDIR INSTALL_CMAKEDIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_install_test.cmake: -D${var}=... is missing")
  endif()
endforeach()

function(run step)
  message(STATUS "[install test] ${step}: ${ARGN}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[install test] ${step} failed (${rc})")
  endif()
endfunction()

function(expect_file path)
  if(NOT EXISTS "${PREFIX}/${path}")
    message(FATAL_ERROR "[install test] not installed: ${PREFIX}/${path}")
  endif()
endfunction()

set(config_args)
if(CONFIG)
  set(config_args --config ${CONFIG})
endif()

# 1. Install.
file(REMOVE_RECURSE "${PREFIX}")
foreach(component smbc_Development smbc_Runtime)
  run("install ${component}" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${PREFIX}"
      --component ${component} ${config_args})
endforeach()
foreach(path ${INSTALL_INCLUDEDIR}/smbc/core/angle.hpp ${INSTALL_INCLUDEDIR}/smbc/control/controller.hpp
             ${INSTALL_INCLUDEDIR}/smbc/calibration/intrinsics.hpp ${INSTALL_INCLUDEDIR}/smbc/calibration/tag_detector.hpp
             ${INSTALL_INCLUDEDIR}/smbc/sim/simulation.hpp
             ${INSTALL_CMAKEDIR}/smbcConfig.cmake ${INSTALL_CMAKEDIR}/smbcConfigVersion.cmake
             ${INSTALL_CMAKEDIR}/smbcTargets.cmake ${INSTALL_BINDIR}/smbc)
  expect_file(${path})
endforeach()

# 2. Configure the consumer from scratch, against PREFIX only (no package registry).
file(REMOVE_RECURSE "${CONSUMER_BINARY_DIR}")
set(configure_args -S "${CONSUMER_SOURCE_DIR}" -B "${CONSUMER_BINARY_DIR}" -G "${GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_PREFIX_PATH=${PREFIX}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF
    "-DSMBC_EXPECTED_VERSION=${VERSION}"
    # The build's own flags: with SMBC_SANITIZE, -fsanitize=address,undefined, without which the
    # sanitized static libraries do not link.
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
if(MAKE_PROGRAM)
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(CONFIG)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${CONFIG}")
endif()
run("configure consumer" ${CMAKE_COMMAND} ${configure_args})

file(STRINGS "${CONSUMER_BINARY_DIR}/CMakeCache.txt" smbc_dir REGEX "^smbc_DIR:")
string(REGEX REPLACE "^smbc_DIR:[A-Z]+=" "" smbc_dir "${smbc_dir}")
if(NOT smbc_dir STREQUAL "${PREFIX}/${INSTALL_CMAKEDIR}")
  message(FATAL_ERROR "[install test] the consumer found smbc in '${smbc_dir}', not in ${PREFIX}/${INSTALL_CMAKEDIR}")
endif()

# What the consumer's target compiles with, transitive usage requirements included.
foreach(property include_directories compile_options)
  file(STRINGS "${CONSUMER_BINARY_DIR}/usage/${property}.txt" ${property})
  message(STATUS "[install test] consumer ${property}: ${${property}}")
endforeach()
if(NOT "${PREFIX}/${INSTALL_INCLUDEDIR}" IN_LIST include_directories)
  message(FATAL_ERROR "[install test] ${PREFIX}/${INSTALL_INCLUDEDIR} is not among the consumer's include directories")
endif()
foreach(dir IN LISTS include_directories)
  string(FIND "${dir}/" "${SOURCE_DIR}/" in_source)
  string(FIND "${dir}/" "${PREFIX}/" in_prefix)  # the prefix may lie in the source tree (build/release/...)
  if(SOURCE_DIR AND in_source EQUAL 0 AND NOT in_prefix EQUAL 0)
    message(FATAL_ERROR "[install test] the consumer got the source tree's ${dir} (not the INSTALL_INTERFACE)")
  endif()
  if(FORBIDDEN_INCLUDE_DIR AND dir STREQUAL FORBIDDEN_INCLUDE_DIR)
    message(FATAL_ERROR "[install test] the consumer got ${dir}: a private dependency's usage requirements leak")
  endif()
endforeach()
if(compile_options MATCHES "-W(all|extra|pedantic|error)")
  message(FATAL_ERROR "[install test] smbc's warning flags reached the consumer: ${compile_options}")
endif()

# 3. Build and run.
run("build consumer" ${CMAKE_COMMAND} --build "${CONSUMER_BINARY_DIR}" -j2 ${config_args})
set(exe "${CONSUMER_BINARY_DIR}/smbc_consumer")
if(CONFIG AND NOT EXISTS "${exe}")
  set(exe "${CONSUMER_BINARY_DIR}/${CONFIG}/smbc_consumer")  # multi-config generators
endif()
execute_process(COMMAND "${exe}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "[install test] ${exe}:\n${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "[install test] the consumer failed (${rc})")
endif()
set(expected "wrap_angle: -1.570796\ncontroller: smc, wheels finite\ntag36h11 codes: 587\nboard: 9x6\nsmbc consumer: OK\n")
if(NOT out STREQUAL expected)
  message(FATAL_ERROR "[install test] the consumer printed\n${out}\ninstead of\n${expected}")
endif()

execute_process(COMMAND "${PREFIX}/${INSTALL_BINDIR}/smbc" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^smbc ${VERSION}")
  message(FATAL_ERROR "[install test] ${PREFIX}/${INSTALL_BINDIR}/smbc --version: exit ${rc}, '${out}${err}'")
endif()
message(STATUS "[install test] passed: ${PREFIX}/${INSTALL_BINDIR}/smbc --version: ${out}")
