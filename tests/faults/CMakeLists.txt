# Fault injection on hybridsim's outputs (label `faults`): a full disk at
# every byte count (an LD_PRELOAD shim that fails write/fsync with ENOSPC),
# read-only targets, signals at random points of a write, two concurrent
# writers, outputs that would overwrite inputs, plugins whose models throw.
# Each prints "tried N, handled M"; each takes seconds to a minute.
add_library(hybrid_enospc_shim MODULE enospc_shim.cpp)
target_link_libraries(hybrid_enospc_shim PRIVATE ${CMAKE_DL_LIBS})
find_package(Python3 COMPONENTS Interpreter)

set(fault_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME faults.full_disk_leaves_previous_files
         COMMAND bash ${fault_dir}/full_disk.sh $<TARGET_FILE:hybridsim> $<TARGET_FILE:hybrid_enospc_shim>)
add_test(NAME faults.readonly_targets_refused_before_the_run COMMAND bash ${fault_dir}/readonly.sh $<TARGET_FILE:hybridsim>)
set_tests_properties(faults.readonly_targets_refused_before_the_run PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME faults.concurrent_runs_leave_one_pair COMMAND bash ${fault_dir}/concurrent.sh $<TARGET_FILE:hybridsim>)
add_test(NAME faults.overwriting_an_input_refused
         COMMAND bash ${fault_dir}/overwrite_input.sh $<TARGET_FILE:hybridsim> $<TARGET_FILE:test_counter_plugin>)
add_test(NAME faults.throwing_plugin_ends_only_its_solution
         COMMAND bash ${fault_dir}/throwing_plugin.sh $<TARGET_FILE:hybridsim> $<TARGET_FILE:test_faulty_model_plugin>)
# Bounded resources: /dev/zero, FIFOs, sparse files, grids over the memory
# budget refused at once; Moreau to t = 1e9 without --out runs flat.
add_test(NAME faults.bounded_inputs_and_memory COMMAND bash ${fault_dir}/bounded_inputs.sh $<TARGET_FILE:hybridsim>)
set(fault_tests faults.full_disk_leaves_previous_files faults.readonly_targets_refused_before_the_run
                faults.concurrent_runs_leave_one_pair faults.overwriting_an_input_refused
                faults.throwing_plugin_ends_only_its_solution faults.bounded_inputs_and_memory)
if(Python3_Interpreter_FOUND)
  add_test(NAME faults.signals_leave_old_or_new_files
           COMMAND bash ${fault_dir}/signals.sh $<TARGET_FILE:hybridsim> ${Python3_EXECUTABLE} 300)
  list(APPEND fault_tests faults.signals_leave_old_or_new_files)
endif()
set_tests_properties(${fault_tests} PROPERTIES LABELS faults TIMEOUT 600 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Standard output that cannot be written (a full disk) is an error too.
add_test(NAME faults.stdout_full_is_an_error
         COMMAND bash -c "out=$(\"$1\" list 2>&1 >/dev/full); s=$?; echo \"$out\"; [[ $s -eq 2 && $out == 'hybridsim: error: cannot write standard output'* && $(wc -l <<<\"$out\") -eq 1 ]]" _ $<TARGET_FILE:hybridsim>)
set_tests_properties(faults.stdout_full_is_an_error PROPERTIES LABELS faults)
