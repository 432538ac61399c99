# hybridsim --plugin: test plugins built in the build tree and a separate
# test executable (a loaded plugin stays in the process's catalogue, so these
# tests must not share a process with app_tests).
add_library(test_counter_plugin MODULE counter_plugin.cpp)
target_link_libraries(test_counter_plugin PRIVATE hybrid::models)
add_library(test_clock_plugin MODULE clock_plugin.cpp)
target_link_libraries(test_clock_plugin PRIVATE hybrid::models)
# Throws where and when asked (faults contained; also tests/faults/throwing_plugin.sh).
add_library(test_faulty_model_plugin MODULE faulty_model_plugin.cpp)
target_link_libraries(test_faulty_model_plugin PRIVATE hybrid::models)
# Certificate domains that make C or D thin (sampled checks' projection).
add_library(test_thin_set_plugin MODULE thin_set_plugin.cpp)
target_link_libraries(test_thin_set_plugin PRIVATE hybrid::models)
set(kinds not_a_plugin wrong_abi throwing name_clash empty)
set(kind_number 1)
foreach(kind IN LISTS kinds)
  add_library(test_${kind}_plugin MODULE bad_plugins.cpp)
  target_compile_definitions(test_${kind}_plugin PRIVATE PLUGIN_KIND=${kind_number})
  target_link_libraries(test_${kind}_plugin PRIVATE hybrid::models)
  math(EXPR kind_number "${kind_number} + 1")
endforeach()

add_executable(plugin_tests plugin_loader_test.cpp faulty_model_test.cpp thin_set_test.cpp)
target_link_libraries(plugin_tests PRIVATE hybridsim_cli hybrid_test_support)
target_compile_definitions(plugin_tests PRIVATE
  COUNTER_PLUGIN="$<TARGET_FILE:test_counter_plugin>"
  CLOCK_PLUGIN="$<TARGET_FILE:test_clock_plugin>"
  FAULTY_MODEL_PLUGIN="$<TARGET_FILE:test_faulty_model_plugin>"
  THIN_SET_PLUGIN="$<TARGET_FILE:test_thin_set_plugin>"
  NOT_A_PLUGIN="$<TARGET_FILE:test_not_a_plugin_plugin>"
  WRONG_ABI_PLUGIN="$<TARGET_FILE:test_wrong_abi_plugin>"
  THROWING_PLUGIN="$<TARGET_FILE:test_throwing_plugin>"
  NAME_CLASH_PLUGIN="$<TARGET_FILE:test_name_clash_plugin>"
  EMPTY_PLUGIN="$<TARGET_FILE:test_empty_plugin>")
add_dependencies(plugin_tests test_counter_plugin test_clock_plugin test_faulty_model_plugin test_thin_set_plugin
                 test_not_a_plugin_plugin
                 test_wrong_abi_plugin test_throwing_plugin test_name_clash_plugin test_empty_plugin)
gtest_discover_tests(plugin_tests DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
