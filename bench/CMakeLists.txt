# Google Benchmark suite: speed is measured here, never asserted in tests.
add_executable(hybrid_bench bouncing_ball_bench.cpp)
target_link_libraries(hybrid_bench PRIVATE hybrid::solvers hybrid::models benchmark::benchmark benchmark::benchmark_main)
