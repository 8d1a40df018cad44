# smbc::sim: the world, plants, exact range sensing, collisions, scenarios.
file(GLOB SMBC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smbc_sim ${SMBC_SIM_SOURCES})
add_library(smbc::sim ALIAS smbc_sim)
target_include_directories(smbc_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)  # include/smbc/sim/
target_compile_features(smbc_sim PUBLIC cxx_std_20)
target_link_libraries(smbc_sim PUBLIC smbc::core smbc::control smbc::calibration opencv_core PRIVATE opencv_imgproc opencv_imgcodecs yaml-cpp $<BUILD_INTERFACE:smbc_warnings>)
smbc_install_library(smbc_sim sim)  # exported as smbc::sim
