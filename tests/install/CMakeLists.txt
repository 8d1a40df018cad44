# The installed package: `cmake --install` this build into a prefix under the build folder, then
# configure, build and run a separate project (consumer/) that uses it with find_package(smbc).
# Label: install. Needs the libraries and the smbc executable built (as every test does).

# The build's flags, for the consumer: add_compile_options/add_link_options of the top-level
# CMakeLists (SMBC_SANITIZE: -fsanitize=address,undefined ...), which this folder inherits. Plain
# flags only (no generator expressions).
get_directory_property(smbc_install_test_compile_options COMPILE_OPTIONS)
get_directory_property(smbc_install_test_link_options LINK_OPTIONS)
list(JOIN smbc_install_test_compile_options " " smbc_install_test_compile_options)
list(JOIN smbc_install_test_link_options " " smbc_install_test_link_options)
string(STRIP "${CMAKE_CXX_FLAGS} ${smbc_install_test_compile_options}" smbc_install_test_cxx_flags)
string(STRIP "${CMAKE_EXE_LINKER_FLAGS} ${smbc_install_test_link_options}" smbc_install_test_linker_flags)

add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DCONFIG=$<CONFIG>
    -DGENERATOR=${CMAKE_GENERATOR}
    -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${smbc_install_test_cxx_flags}"
    "-DLINKER_FLAGS=${smbc_install_test_linker_flags}"
    -DVERSION=${PROJECT_VERSION}
    -DINSTALL_BINDIR=${CMAKE_INSTALL_BINDIR}
    -DINSTALL_INCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
    -DINSTALL_CMAKEDIR=${SMBC_INSTALL_CMAKEDIR}
    -DFORBIDDEN_INCLUDE_DIR=${APRILTAG_INCLUDE_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(install.find_package PROPERTIES LABELS install TIMEOUT 120)
