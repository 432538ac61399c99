# The hybridsim program (CLI11 and nlohmann/json are found at the top level).

add_library(hybridsim_cli STATIC
  hybridsim/arc_command.cpp
  hybridsim/check_command.cpp
  hybridsim/cli_values.cpp
  hybridsim/compare_command.cpp
  hybridsim/paper_command.cpp
  hybridsim/plot_command.cpp
  hybridsim/run_command.cpp
  hybridsim/summary_json.cpp)
target_include_directories(hybridsim_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hybridsim_cli PUBLIC hybrid::models hybrid::solvers hybrid::verification CLI11::CLI11
                      nlohmann_json::nlohmann_json)

# The plot script: found next to an installed hybridsim (../share/hybrid),
# else at its source path (a build-time definition, never committed).
target_compile_definitions(hybridsim_cli PRIVATE HYBRID_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/hybrid_plot.py")
install(FILES plot/hybrid_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/hybrid)

add_executable(hybridsim hybridsim/main.cpp)
target_link_libraries(hybridsim PRIVATE hybridsim_cli)
install(TARGETS hybridsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
