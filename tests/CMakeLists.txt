# GoogleTest suites, one folder per part of the library and one executable
# per folder (few executables keep the build lean on a 2-core CI machine).
# Every *_test.cpp in a folder belongs to that folder's executable.
include(GoogleTest)

add_library(hybrid_test_support INTERFACE)
target_include_directories(hybrid_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(hybrid_test_support INTERFACE hybrid::verification GTest::gtest GTest::gtest_main)

function(hybrid_test_suite name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE hybrid_test_support ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

hybrid_test_suite(core_tests core hybrid::core)
hybrid_test_suite(solver_tests solvers hybrid::solvers hybrid::models)
hybrid_test_suite(verification_tests verification hybrid::verification hybrid::solvers hybrid::models)
hybrid_test_suite(model_tests models hybrid::models hybrid::solvers)
# Its own executable: it replaces the global operator new.
hybrid_test_suite(allocation_tests allocation hybrid::models hybrid::solvers)

if(HYBRID_BUILD_APPS)
  add_subdirectory(apps)
  add_subdirectory(plugins)
  add_subdirectory(faults)
endif()
add_subdirectory(install_consumer)

# The repository itself: it stands alone, its test names are readable, its
# C++ is formatted with .clang-format.
add_test(NAME repo.no_outside_references
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/repo/no_outside_references.sh ${PROJECT_SOURCE_DIR})
add_test(NAME repo.test_names_are_readable
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/repo/test_names_are_readable.sh ${PROJECT_BINARY_DIR})
find_program(HYBRID_CLANG_FORMAT NAMES clang-format-14 clang-format)
add_test(NAME repo.clang_format
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/repo/clang_format.sh ${PROJECT_SOURCE_DIR} "${HYBRID_CLANG_FORMAT}")
set_tests_properties(repo.clang_format PROPERTIES SKIP_RETURN_CODE 77)
