# Google Benchmark suite: speed is measured here, never asserted in tests.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
# sampled_check_bench.cpp times `hybridsim check` itself (run_check): only
# with the program's library.
if(NOT TARGET hybridsim_cli)
  list(REMOVE_ITEM bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/sampled_check_bench.cpp)
endif()
add_executable(hybrid_bench ${bench_sources})
# SUNDIALS directly: cvode_vs_raw_bench.cpp drives the CVODE C API by hand
# as the baseline for hybrid::simulate.
target_link_libraries(hybrid_bench PRIVATE hybrid::solvers hybrid::models benchmark::benchmark benchmark::benchmark_main
                      SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
if(TARGET hybridsim_cli)
  target_link_libraries(hybrid_bench PRIVATE hybridsim_cli)
endif()
