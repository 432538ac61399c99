# Examples of the user guide are compiled and run by CTest, so the guide
# cannot drift from the code.
add_executable(example_bouncing_ball bouncing_ball.cpp)
target_link_libraries(example_bouncing_ball PRIVATE hybrid::solvers)
add_test(NAME docs.example_bouncing_ball COMMAND example_bouncing_ball)
set_tests_properties(docs.example_bouncing_ball PROPERTIES
  PASS_REGULAR_EXPRESSION "impact 1 at t = 0.451524")

# The plugin example (docs/examples/plugin), built from the install tree
# and used through the installed hybridsim; the script checks each step's
# exit status and the closed-form jump times itself.
if(HYBRID_BUILD_APPS)
  add_test(NAME docs.example_plugin
    COMMAND ${CMAKE_COMMAND}
      -DHYBRID_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DPLUGIN_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/plugin
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/plugin_work
      -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DBUILD_TYPE=$<IF:$<CONFIG:>,${CMAKE_BUILD_TYPE},$<CONFIG>>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/plugin/run_plugin_example.cmake)
  set_tests_properties(docs.example_plugin PROPERTIES TIMEOUT 600)
endif()

# The committed model catalogue is what scripts/model_catalogue writes now.
if(HYBRID_BUILD_APPS)
  add_test(NAME docs.model_catalogue_is_current
    COMMAND bash -c "bash '${PROJECT_SOURCE_DIR}/scripts/model_catalogue' '$<TARGET_FILE:hybridsim>' | diff -u '${PROJECT_SOURCE_DIR}/docs/model_catalogue.md' -")
endif()

# Data that depend on hybrid time: the sample-and-hold loop in its two
# forms against the closed-form recursion (the program exits 1 when off).
add_executable(example_sample_and_hold sample_and_hold.cpp)
target_link_libraries(example_sample_and_hold PRIVATE hybrid::solvers)
add_test(NAME docs.example_sample_and_hold COMMAND example_sample_and_hold)

add_executable(example_certificate_and_comparison certificate_and_comparison.cpp)
target_link_libraries(example_certificate_and_comparison PRIVATE hybrid::solvers hybrid::models hybrid::verification)
add_test(NAME docs.example_certificate_and_comparison COMMAND example_certificate_and_comparison)

# The user guide's one-line plugin (HYBRID_REGISTER_MODEL), built in the
# build tree and run by the build tree's hybridsim as the guide shows it;
# from x0 = 0 the k-th reset of x' = 4 is at t = k/4 exactly.
add_library(example_counter_plugin MODULE counter_plugin.cpp)
target_link_libraries(example_counter_plugin PRIVATE hybrid::models)
if(HYBRID_BUILD_APPS)
  add_test(NAME docs.example_counter_plugin
    COMMAND hybridsim --plugin $<TARGET_FILE:example_counter_plugin> run counter --param rate=4 --tspan 0,1
      --out ${CMAKE_CURRENT_BINARY_DIR}/counter.csv)
  set_tests_properties(docs.example_counter_plugin PROPERTIES
    PASS_REGULAR_EXPRESSION "jump +1 at t = 0\\.25\n.*jump +2 at t = 0\\.5\n.*jump +3 at t = 0\\.75\n")
endif()

# Every ```cpp block of the user guide and the README is an excerpt of one
# of the examples above (each built and run by its test), so a snippet
# cannot drift from code that compiles. The second test feeds the checker
# drifted_snippets.md: its excerpt accepted, its two drifted blocks refused.
set(compiled_examples bouncing_ball.cpp certificate_and_comparison.cpp counter_plugin.cpp plugin/thermostat_plugin.cpp
                      sample_and_hold.cpp)
list(TRANSFORM compiled_examples PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
string(JOIN "|" compiled_examples_arg ${compiled_examples})
add_test(NAME docs.user_guide_snippets_compile
  COMMAND ${CMAKE_COMMAND} "-DDOCS=${PROJECT_SOURCE_DIR}/docs/user_guide.md|${PROJECT_SOURCE_DIR}/README.md"
    "-DEXAMPLES=${compiled_examples_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_snippets.cmake)
add_test(NAME docs.snippet_check_refuses_drift
  COMMAND ${CMAKE_COMMAND} "-DDOCS=${CMAKE_CURRENT_SOURCE_DIR}/drifted_snippets.md"
    "-DEXAMPLES=${compiled_examples_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_snippets.cmake)
set_tests_properties(docs.snippet_check_refuses_drift PROPERTIES PASS_REGULAR_EXPRESSION
  "drifted_snippets.md:5: excerpt of [^\n]*bouncing_ball.cpp\n.*drifted_snippets.md:16: the cpp block is not an excerpt of a compiled example \\(first line found in no example:\n +double gravity = 9\\.81, restitution = 0\\.9[^\n]*\\).*drifted_snippets.md:27: the cpp block is not an excerpt of a compiled example \\(every line is in an example, but not as one excerpt in this order\\).*2 snippet\\(s\\) drifted")
