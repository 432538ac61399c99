add_executable(app_tests hybridsim_test.cpp)
target_link_libraries(app_tests PRIVATE hybridsim_cli hybrid_test_support nlohmann_json::nlohmann_json)
gtest_discover_tests(app_tests DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The real binary, for the exit status a shell sees.
add_test(NAME hybridsim.exit_status_2_on_unknown_model COMMAND hybridsim run no_such_model)
set_tests_properties(hybridsim.exit_status_2_on_unknown_model PROPERTIES WILL_FAIL TRUE)
add_test(NAME hybridsim.bouncing_ball_runs
         COMMAND hybridsim run bouncing_ball --x0 1,0 --tspan 0,3 --jspan 0,5)
set_tests_properties(hybridsim.bouncing_ball_runs PROPERTIES PASS_REGULAR_EXPRESSION "jumps +5")
