cmake_minimum_required(VERSION 3.25)
project(smbc VERSION 0.1.0 LANGUAGES CXX)

# Dependency direction (DESIGN.md): apps -> vision / sim -> calibration / control -> core.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SMBC_WERROR "Treat warnings as errors" OFF)
option(SMBC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SMBC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SMBC_BUILD_BENCH "Build the Google Benchmark programs" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

add_library(smbc_warnings INTERFACE)
target_compile_options(smbc_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports std::variant and std::string members as "maybe uninitialized" or "overlapping"
  # after inlining (GCC bugs 105329, 107138): false positives that -Werror would turn into failures.
  target_compile_options(smbc_warnings INTERFACE -Wno-maybe-uninitialized -Wno-restrict)
endif()
if(SMBC_WERROR)
  target_compile_options(smbc_warnings INTERFACE -Werror)
endif()
if(SMBC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio highgui aruco)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

# Installable CMake package (find_package(smbc)): install rules, smbc_install_library().
include(${PROJECT_SOURCE_DIR}/cmake/smbcInstall.cmake)

add_subdirectory(core)
add_subdirectory(control)
add_subdirectory(calibration)
add_subdirectory(vision)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(apps)

# The package: smbcTargets.cmake (smbc::core ... with the smbc:: namespace), smbcConfig.cmake (finds
# the dependencies again) and smbcConfigVersion.cmake, under lib/cmake/smbc/.
include(CMakePackageConfigHelpers)
smbc_package_dependencies(SMBC_PACKAGE_OPENCV_COMPONENTS
  TARGETS smbc_core smbc_control smbc_calibration smbc_vision smbc_sim smbc_io smbc_apriltag)
list(JOIN SMBC_PACKAGE_OPENCV_COMPONENTS " " SMBC_PACKAGE_OPENCV_COMPONENTS)
install(EXPORT smbcTargets NAMESPACE smbc:: FILE smbcTargets.cmake
        DESTINATION ${SMBC_INSTALL_CMAKEDIR} COMPONENT smbc_Development)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/smbcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/smbcConfig.cmake INSTALL_DESTINATION ${SMBC_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/smbcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/smbcConfig.cmake ${PROJECT_BINARY_DIR}/smbcConfigVersion.cmake
        DESTINATION ${SMBC_INSTALL_CMAKEDIR} COMPONENT smbc_Development)

if(SMBC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SMBC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
