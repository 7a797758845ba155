# Benchmarks (Google Benchmark): speed is measured here, never asserted in tests.
find_package(benchmark REQUIRED)
add_executable(motor_fit_bench motor_fit_bench.cpp)
target_link_libraries(motor_fit_bench PRIVATE axo::ident benchmark::benchmark)
target_compile_definitions(motor_fit_bench PRIVATE AXO_BENCH_SOURCE_DIR="${AXO_SOURCE_DIR}")
add_executable(runtime_bench runtime_bench.cpp)
target_link_libraries(runtime_bench PRIVATE axo::ident benchmark::benchmark)
