# GoogleTest suites, one folder per part of the library. Few executables
# (one per part) keep the build lean on a 2-core CI machine.
include(GoogleTest)

add_library(hybrid_test_support INTERFACE)
target_include_directories(hybrid_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(hybrid_test_support INTERFACE hybrid::verification GTest::gtest GTest::gtest_main)

add_executable(core_tests
  core/state_set_test.cpp
  core/hybrid_arc_test.cpp
  core/options_test.cpp)
target_link_libraries(core_tests PRIVATE hybrid::core hybrid_test_support)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

add_executable(solver_tests
  solvers/bouncing_ball_test.cpp
  solvers/known_answers_test.cpp
  solvers/cvode_pitfalls_test.cpp
  solvers/engine_semantics_test.cpp)
target_link_libraries(solver_tests PRIVATE hybrid::solvers hybrid::models hybrid_test_support)
gtest_discover_tests(solver_tests DISCOVERY_TIMEOUT 60)

add_executable(verification_tests
  verification/arc_invariants_test.cpp)
target_link_libraries(verification_tests PRIVATE hybrid::models hybrid_test_support)
gtest_discover_tests(verification_tests DISCOVERY_TIMEOUT 60)

add_executable(model_tests
  models/registry_test.cpp)
target_link_libraries(model_tests PRIVATE hybrid::models hybrid::solvers hybrid_test_support)
gtest_discover_tests(model_tests DISCOVERY_TIMEOUT 60)

if(HYBRID_BUILD_APPS)
  add_subdirectory(apps)
endif()
add_subdirectory(install_consumer)
