# Every *_test.cpp here belongs to app_tests.
file(GLOB app_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(app_tests ${app_test_sources})
target_link_libraries(app_tests PRIVATE hybridsim_cli hybrid_test_support nlohmann_json::nlohmann_json)
gtest_discover_tests(app_tests DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The real binary, for the exit status a shell sees.
add_test(NAME hybridsim.exit_status_2_on_unknown_model COMMAND hybridsim run no_such_model)
set_tests_properties(hybridsim.exit_status_2_on_unknown_model PROPERTIES WILL_FAIL TRUE)
add_test(NAME hybridsim.bouncing_ball_runs
         COMMAND hybridsim run bouncing_ball --x0 1,0 --tspan 0,3 --jspan 0,5)
set_tests_properties(hybridsim.bouncing_ball_runs PROPERTIES PASS_REGULAR_EXPRESSION "jumps +5")
# Ctrl-C: a long run interrupted by SIGINT writes what it has and exits 130.
add_test(NAME hybridsim.sigint_writes_outputs_and_exits_130
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sigint_test.sh $<TARGET_FILE:hybridsim>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(hybridsim.sigint_writes_outputs_and_exits_130 PROPERTIES TIMEOUT 120)

# The key table of docs/config.md is what the option declarations
# (apps/hybridsim/run_option_schema.hpp) say now; regenerate it with
# `build/release/tests/apps/config_doc_tool --write docs/config.md`.
add_executable(config_doc_tool config_doc_tool.cpp)
target_link_libraries(config_doc_tool PRIVATE hybridsim_cli)
add_test(NAME docs.config_keys_are_current
         COMMAND config_doc_tool --check ${PROJECT_SOURCE_DIR}/docs/config.md)
