# smbc::control: the paper's controller. core and Eigen only: no OpenCV, no I/O.
file(GLOB SMBC_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smbc_control ${SMBC_CONTROL_SOURCES})
add_library(smbc::control ALIAS smbc_control)
target_include_directories(smbc_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smbc_control PUBLIC smbc::core Eigen3::Eigen PRIVATE smbc_warnings)
