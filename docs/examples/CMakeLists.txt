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

add_executable(example_certificate_and_comparison certificate_and_comparison.cpp)
target_link_libraries(example_certificate_and_comparison PRIVATE hybrid::solvers hybrid::models hybrid::verification)
add_test(NAME docs.example_certificate_and_comparison COMMAND example_certificate_and_comparison)
