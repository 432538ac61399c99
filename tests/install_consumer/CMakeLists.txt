# Installs this build into a scratch prefix, then configures, builds and runs
# an outside project that does find_package(hybrid REQUIRED): the install
# tree can never silently break.
add_test(NAME install_consumer.builds_and_runs
  COMMAND ${CMAKE_COMMAND}
    -DHYBRID_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=$<IF:$<CONFIG:>,${CMAKE_BUILD_TYPE},$<CONFIG>>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install_consumer.builds_and_runs PROPERTIES
  PASS_REGULAR_EXPRESSION "consumer: 3 jumps, first at 0.4515" TIMEOUT 600)
