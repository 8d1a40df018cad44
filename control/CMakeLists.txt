# smbc::control: the paper's controller. core and Eigen only: no OpenCV, no I/O.
file(GLOB SMBC_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smbc_control ${SMBC_CONTROL_SOURCES})
add_library(smbc::control ALIAS smbc_control)
target_include_directories(smbc_control PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)  # include/smbc/control/
target_compile_features(smbc_control PUBLIC cxx_std_20)
target_link_libraries(smbc_control PUBLIC smbc::core Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:smbc_warnings>)
smbc_install_library(smbc_control control)  # exported as smbc::control
