# smbc::core: what every module needs once (angles, the input error, the YAML reader, atomic
# output files, number formatting, enum name tables, the occupancy grid and its ray caster, the
# range sensor's ray layout). Eigen and yaml-cpp only.
file(GLOB SMBC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smbc_core ${SMBC_CORE_SOURCES})
add_library(smbc::core ALIAS smbc_core)
target_include_directories(smbc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smbc_core PUBLIC Eigen3::Eigen yaml-cpp PRIVATE smbc_warnings)
