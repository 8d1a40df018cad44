# Google Benchmark programs. Run: build/release/bench/smbc_bench --benchmark_repetitions=5
add_executable(smbc_bench controller_bench.cpp simulation_bench.cpp render_bench.cpp)
target_link_libraries(smbc_bench PRIVATE smbc::sim smbc::calibration smbc::control benchmark::benchmark_main smbc_warnings)
target_compile_definitions(smbc_bench PRIVATE SMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
