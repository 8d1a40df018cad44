file(GLOB SMBC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smbc ${SMBC_APP_SOURCES})
target_link_libraries(smbc PRIVATE smbc::sim smbc::vision smbc::io smbc::calibration smbc::control smbc::core CLI11::CLI11 nlohmann_json::nlohmann_json
                      opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_highgui yaml-cpp smbc_warnings)
target_compile_definitions(smbc PRIVATE SMBC_VERSION="${PROJECT_VERSION}")
install(TARGETS smbc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT smbc_Runtime)
