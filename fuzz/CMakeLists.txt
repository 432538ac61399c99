# libFuzzer targets of hybridsim's command-line parser and of its config
# file parser (run --config) (HYBRID_BUILD_FUZZ=ON, clang only). Use a build directory of its own: the libraries are compiled
# with coverage instrumentation and ASan/UBSan there.
#
#   cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#         -DHYBRID_BUILD_FUZZ=ON -DHYBRID_BUILD_BENCH=OFF
#   cmake --build build/fuzz -j2 --target hybridsim_cli_fuzz hybridsim_config_fuzz
#   (cd build/fuzz && ctest -L fuzz --output-on-failure)   # 60 s each
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "HYBRID_BUILD_FUZZ needs clang (libFuzzer); the compiler is ${CMAKE_CXX_COMPILER_ID}: "
                  "no fuzz target (configure with -DCMAKE_CXX_COMPILER=clang++)")
  return()
endif()

set(hybrid_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
# Coverage feedback from the code under test, not only from the harness.
foreach(t hybrid_core hybrid_solvers hybrid_models hybrid_verification hybridsim_cli)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link ${hybrid_fuzz_sanitizers} -fno-omit-frame-pointer)
  target_link_options(${t} INTERFACE ${hybrid_fuzz_sanitizers})
endforeach()

add_executable(hybridsim_cli_fuzz hybridsim_cli_fuzz.cpp)
target_compile_options(hybridsim_cli_fuzz PRIVATE -fsanitize=fuzzer ${hybrid_fuzz_sanitizers} -fno-omit-frame-pointer)
target_link_options(hybridsim_cli_fuzz PRIVATE -fsanitize=fuzzer ${hybrid_fuzz_sanitizers})
target_link_libraries(hybridsim_cli_fuzz PRIVATE hybridsim_cli)

add_executable(hybridsim_config_fuzz hybridsim_config_fuzz.cpp)
target_compile_options(hybridsim_config_fuzz PRIVATE -fsanitize=fuzzer ${hybrid_fuzz_sanitizers} -fno-omit-frame-pointer)
target_link_options(hybridsim_config_fuzz PRIVATE -fsanitize=fuzzer ${hybrid_fuzz_sanitizers})
target_link_libraries(hybridsim_config_fuzz PRIVATE hybridsim_cli)

if(HYBRID_BUILD_TESTS)
  # 60 s of fuzzing; only in builds with HYBRID_BUILD_FUZZ=ON, label `fuzz`
  # (ctest -L fuzz; ctest -LE fuzz leaves it out). New inputs go to the
  # build tree's corpus; fuzz/corpus holds the seeds, fuzz/hybridsim.dict
  # the option names.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
  file(MAKE_DIRECTORY ${work}/corpus)
  add_test(NAME fuzz.hybridsim_cli
           COMMAND hybridsim_cli_fuzz -max_total_time=60 -timeout=30 -rss_limit_mb=2048 -max_len=512
                   -dict=${CMAKE_CURRENT_SOURCE_DIR}/hybridsim.dict -print_final_stats=1
                   ${work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus
           WORKING_DIRECTORY ${work})
  set_tests_properties(fuzz.hybridsim_cli PROPERTIES LABELS fuzz TIMEOUT 240)
endif()

if(HYBRID_BUILD_TESTS)
  # The config parser: the first input byte picks the format ('J' JSON,
  # else TOML); fuzz/config_corpus holds the seeds, fuzz/config.dict the keys.
  set(config_work ${CMAKE_CURRENT_BINARY_DIR}/config_work)
  file(MAKE_DIRECTORY ${config_work}/corpus)
  add_test(NAME fuzz.hybridsim_config
           COMMAND hybridsim_config_fuzz -max_total_time=60 -timeout=30 -rss_limit_mb=2048 -max_len=2048
                   -dict=${CMAKE_CURRENT_SOURCE_DIR}/config.dict -print_final_stats=1
                   ${config_work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/config_corpus
           WORKING_DIRECTORY ${config_work})
  set_tests_properties(fuzz.hybridsim_config PROPERTIES LABELS fuzz TIMEOUT 240)
endif()
