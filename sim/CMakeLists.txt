# smbc::sim: the world, plants, exact range sensing, collisions, scenarios.
file(GLOB SMBC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smbc_sim ${SMBC_SIM_SOURCES})
add_library(smbc::sim ALIAS smbc_sim)
target_include_directories(smbc_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smbc_sim PUBLIC smbc::core smbc::control smbc::calibration opencv_core PRIVATE opencv_imgproc opencv_imgcodecs yaml-cpp smbc_warnings)
