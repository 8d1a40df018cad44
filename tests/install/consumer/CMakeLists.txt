# A project outside smbc that uses the installed package (run by ../run_install_test.cmake with
# -DCMAKE_PREFIX_PATH=<prefix> -DSMBC_EXPECTED_VERSION=<version>).
cmake_minimum_required(VERSION 3.25)
project(smbc_install_consumer LANGUAGES CXX)
# No CMAKE_CXX_STANDARD: C++20 has to come from smbc's targets (cxx_std_20, PUBLIC); main.cpp checks.

set(smbc_modules core control calibration vision sim)
find_package(smbc ${SMBC_EXPECTED_VERSION} REQUIRED COMPONENTS ${smbc_modules})
message(STATUS "smbc ${smbc_VERSION} from ${smbc_DIR}")

# Usage requirements of the exported targets. Every dependency must be a target (a plain name
# would silently become -lname); PRIVATE ones come as $<LINK_ONLY:...> (linked, no usage
# requirements); libapriltag is never more than that (no public header includes it), and yaml-cpp
# is public on core only (smbc/core/yaml_reader.hpp includes it).
foreach(module IN LISTS smbc_modules)
  set(target smbc::${module})
  if(NOT TARGET ${target})
    message(FATAL_ERROR "find_package(smbc) did not define ${target}")
  endif()
  get_target_property(deps ${target} INTERFACE_LINK_LIBRARIES)
  if(NOT deps)
    set(deps)
  endif()
  set(public)
  foreach(dep IN LISTS deps)
    if(dep STREQUAL "$<LINK_ONLY:>")
      continue()  # a PRIVATE $<BUILD_INTERFACE:...> dependency (the warning flags), empty once installed
    elseif(dep MATCHES "^\\$<LINK_ONLY:([^$<>]+)>$")
      set(name ${CMAKE_MATCH_1})
    elseif(dep MATCHES "[$<>]")
      message(FATAL_ERROR "${target}: unexpected entry '${dep}' in INTERFACE_LINK_LIBRARIES")
    else()
      set(name ${dep})
      list(APPEND public ${name})
    endif()
    if(NOT TARGET ${name})
      message(FATAL_ERROR "${target} links '${name}', which is not a target after find_package(smbc)")
    endif()
    if(name MATCHES "warnings")
      message(FATAL_ERROR "${target}: the build's warning flags target '${name}' was exported")
    endif()
  endforeach()
  if("smbc::apriltag" IN_LIST public)
    message(FATAL_ERROR "${target} links smbc::apriltag PUBLIC (no public header includes apriltag)")
  endif()
  if(module STREQUAL "core" AND NOT "yaml-cpp" IN_LIST public)
    message(FATAL_ERROR "smbc::core must link yaml-cpp PUBLIC (smbc/core/yaml_reader.hpp includes it)")
  elseif(NOT module STREQUAL "core" AND "yaml-cpp" IN_LIST public)
    message(FATAL_ERROR "${target} links yaml-cpp PUBLIC: only smbc::core's headers include it")
  endif()
  message(STATUS "${target}: public [${public}], all [${deps}]")
endforeach()

add_executable(smbc_consumer main.cpp)
target_link_libraries(smbc_consumer PRIVATE smbc::core smbc::control smbc::calibration smbc::vision smbc::sim)

# What smbc_consumer compiles with, transitive usage requirements included, one entry a line:
# checked by the test script (smbc's include/ yes; apriltag's and the warning flags no).
foreach(property INCLUDE_DIRECTORIES COMPILE_OPTIONS COMPILE_DEFINITIONS)
  string(TOLOWER ${property} file)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/usage/${file}.txt
       CONTENT "$<JOIN:$<TARGET_PROPERTY:smbc_consumer,${property}>,\n>\n")
endforeach()
