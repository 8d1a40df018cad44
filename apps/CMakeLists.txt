# The command line: every command in smbc_cli (a library, so that the bad-input catalogue can run
# it in-process), and main.cpp alone in the executable.
file(GLOB SMBC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SMBC_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(smbc_cli STATIC ${SMBC_APP_SOURCES})
target_include_directories(smbc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smbc_cli PUBLIC smbc::sim smbc::vision smbc::io smbc::calibration smbc::control smbc::core CLI11::CLI11
                      nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_highgui
                      yaml-cpp PRIVATE smbc_warnings)
target_compile_definitions(smbc_cli PRIVATE SMBC_VERSION="${PROJECT_VERSION}")
add_executable(smbc main.cpp)
target_link_libraries(smbc PRIVATE smbc_cli smbc_warnings)
install(TARGETS smbc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT smbc_Runtime)
