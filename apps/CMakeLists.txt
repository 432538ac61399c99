# The hybridsim program (CLI11 and nlohmann/json are found at the top level).

add_library(hybridsim_cli STATIC
  hybridsim/arc_command.cpp
  hybridsim/cli_values.cpp
  hybridsim/compare_command.cpp
  hybridsim/run_command.cpp
  hybridsim/summary_json.cpp)
target_include_directories(hybridsim_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hybridsim_cli PUBLIC hybrid::models hybrid::solvers hybrid::verification CLI11::CLI11
                      nlohmann_json::nlohmann_json)

add_executable(hybridsim hybridsim/main.cpp)
target_link_libraries(hybridsim PRIVATE hybridsim_cli)
install(TARGETS hybridsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
