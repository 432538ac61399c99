# cmake -P script (CTest docs.example_plugin): what a user does with the
# plugin example, from the install tree: install libhybrid and hybridsim
# into a scratch prefix, build the plugin against it, and use the model
# through the installed hybridsim with list, describe, run, check and plot.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
set(hybridsim "${prefix}/bin/hybridsim")

function(step what expected_rc)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "${what}: exit ${rc}, expected ${expected_rc}:\n${out}\n${err}")
  endif()
  message("== ${what}\n${out}")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

step("install" 0 ${CMAKE_COMMAND} --install "${HYBRID_BUILD_DIR}" --prefix "${prefix}")
step("configure plugin" 0 ${CMAKE_COMMAND} -S "${PLUGIN_SOURCE_DIR}" -B "${WORK_DIR}/build"
     -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
step("build plugin" 0 ${CMAKE_COMMAND} --build "${WORK_DIR}/build")
set(plugin "${WORK_DIR}/build/libthermostat_plugin.so")
step("list" 0 ${hybridsim} --plugin ${plugin} list)
step("describe" 0 ${hybridsim} --plugin ${plugin} describe thermostat)
# The plugin's description in words, and its sets with the component names.
foreach(expected "jump: q\\+ = 1 - q" "z >= 18")
  if(NOT step_output MATCHES "${expected}")
    message(FATAL_ERROR "describe: expected '${expected}' in:\n${step_output}")
  endif()
endforeach()
step("run" 0 ${hybridsim} --plugin ${plugin} run thermostat --tspan 0,2 --rtol 1e-10 --atol 1e-12
     --out "${WORK_DIR}/thermostat.csv")
# The closed form from x0 = (20, 1): heating z = 30 − 10 e^{−t} reaches 22 at
# t1 = ln(10/8) = 0.2231435513; cooling z = 10 + 12 e^{−t} reaches 18 after
# ln 1.5, t2 = 0.6286086594; heating from 18 again takes ln 1.5,
# t3 = 1.0340737675. rtol 1e-10 locates events to ~1e-9: 7 digits compared.
foreach(expected "jump +1 at t = 0\\.2231435" "jump +2 at t = 0\\.6286086" "jump +3 at t = 1\\.0340737")
  if(NOT step_output MATCHES "${expected}")
    message(FATAL_ERROR "run: expected '${expected}' (closed form) in:\n${step_output}")
  endif()
endforeach()
# The certificate holds with the default heater (z_out + heat = 30 > z_min)
# and fails when the heater cannot lift z above z_min (heat = 5: 15 < 18):
# check's exit status is 0 and 1.
step("check holds" 0 ${hybridsim} --plugin ${plugin} check thermostat --lyapunov band-distance --samples 4000)
step("check fails" 1 ${hybridsim} --plugin ${plugin} check thermostat --lyapunov band-distance --samples 4000
     --param heat=5)
step("plot" 0 ${hybridsim} --plugin ${plugin} plot "${WORK_DIR}/thermostat.csv" --out "${WORK_DIR}/thermostat.png")
if(NOT EXISTS "${WORK_DIR}/thermostat.png")
  message(FATAL_ERROR "plot wrote no thermostat.png")
endif()
message("plugin example: all steps passed")
