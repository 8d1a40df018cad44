# Google Benchmark programs. Run: build/release/bench/smbc_bench --benchmark_repetitions=5
add_executable(smbc_bench controller_bench.cpp simulation_bench.cpp render_bench.cpp vision_bench.cpp)
target_link_libraries(smbc_bench PRIVATE smbc::vision smbc::sim smbc::calibration smbc::control opencv_aruco opencv_videoio
                      opencv_imgproc benchmark::benchmark_main smbc_warnings)
target_compile_definitions(smbc_bench PRIVATE SMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The `smbc run` frame-to-command latency and overload (not Google Benchmark). Run: build/release/bench/smbc_run_latency_bench
add_executable(smbc_run_latency_bench run_latency_bench.cpp)
target_link_libraries(smbc_run_latency_bench PRIVATE smbc::vision smbc::io smbc::sim smbc_warnings)
# It times the commands as smbc run makes them: apps/robot_commands.hpp (header-only).
target_include_directories(smbc_run_latency_bench PRIVATE ${PROJECT_SOURCE_DIR})
