# smbc::core: what every module needs once (angles, the input error, the YAML reader, atomic
# output files, number formatting, enum name tables, the occupancy grid and its ray caster, the
# range sensor's ray layout). Eigen and yaml-cpp only.
file(GLOB SMBC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smbc_core ${SMBC_CORE_SOURCES})
add_library(smbc::core ALIAS smbc_core)
target_include_directories(smbc_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)  # include/smbc/core/
target_compile_features(smbc_core PUBLIC cxx_std_20)
target_link_libraries(smbc_core PUBLIC Eigen3::Eigen yaml-cpp PRIVATE $<BUILD_INTERFACE:smbc_warnings>)
smbc_install_library(smbc_core core)  # exported as smbc::core
