# Examples of the user guide are compiled and run by CTest, so the guide
# cannot drift from the code.
add_executable(example_bouncing_ball bouncing_ball.cpp)
target_link_libraries(example_bouncing_ball PRIVATE hybrid::solvers)
add_test(NAME docs.example_bouncing_ball COMMAND example_bouncing_ball)
set_tests_properties(docs.example_bouncing_ball PROPERTIES
  PASS_REGULAR_EXPRESSION "impact 1 at t = 0.451524")
