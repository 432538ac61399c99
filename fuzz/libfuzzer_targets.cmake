# libFuzzer targets of hybridsim's command-line parser and of its config
# file parser (run --config) (HYBRID_BUILD_FUZZ=ON, clang only; included by
# fuzz/CMakeLists.txt). Use a build directory of its own: the libraries are
# compiled with coverage instrumentation and ASan/UBSan there.
#
#   cmake --preset fuzz && cmake --build --preset fuzz   # build/fuzz, clang++
#   ctest --preset fuzz                                  # HYBRID_FUZZ_SECONDS each (default 60)
#
# fuzz/ci_fuzz.sh does the same for CI and shows any crashing input.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "HYBRID_BUILD_FUZZ needs clang (libFuzzer); the compiler is ${CMAKE_CXX_COMPILER_ID}: "
                  "no fuzz target (configure with -DCMAKE_CXX_COMPILER=clang++)")
  return()
endif()

set(HYBRID_FUZZ_SECONDS 60 CACHE STRING "How long each fuzz test (ctest -L '^fuzz$') fuzzes, in seconds")

# What is instrumented. The fuzz build must stay under 5 minutes on CI's 2
# cores from cold: with coverage, ASan and UBSan on every library it took
# 13m51s of CPU (about 7 min on 2 cores). So:
#  - the CLI and config layers (hybridsim_cli), which the harnesses are
#    about: coverage feedback, ASan and UBSan;
#  - the libraries under them (engine, solvers, models, verification):
#    coverage feedback only (about half the compile time of full
#    instrumentation); their own tests run under ASan/UBSan (preset asan);
#  - `paper` and `plot` (apps/hybridsim/paper_*.cpp, plot_*.cpp), which the
#    harnesses never run (the cli target skips them, the config target
#    simulates nothing): -O0, no instrumentation (a third of the time).
# Measured cold (no ccache, -j2, on a machine loaded by other builds, so CPU
# time is the number that transfers): 9m55s of CPU (user 9m07s + sys 48s),
# i.e. about 5 min on 2 idle cores: at the limit, not clearly under it.
set(hybrid_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
foreach(t hybrid_core hybrid_solvers hybrid_models hybrid_verification)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
target_compile_options(hybridsim_cli PRIVATE -fsanitize=fuzzer-no-link ${hybrid_fuzz_sanitizers} -fno-omit-frame-pointer)
target_link_options(hybridsim_cli INTERFACE ${hybrid_fuzz_sanitizers})
get_target_property(hybrid_fuzz_never_run hybridsim_cli SOURCES)
list(FILTER hybrid_fuzz_never_run INCLUDE REGEX "/(paper|plot)_[a-z0-9_]+\\.cpp$")
set_source_files_properties(${hybrid_fuzz_never_run} TARGET_DIRECTORY hybridsim_cli
                            PROPERTIES COMPILE_OPTIONS "-O0;-g0;-fno-sanitize=all")

foreach(harness cli config)
  add_executable(hybridsim_${harness}_fuzz hybridsim_${harness}_fuzz.cpp)
  target_compile_options(hybridsim_${harness}_fuzz PRIVATE -fsanitize=fuzzer ${hybrid_fuzz_sanitizers}
                                                           -fno-omit-frame-pointer)
  target_link_options(hybridsim_${harness}_fuzz PRIVATE -fsanitize=fuzzer ${hybrid_fuzz_sanitizers})
  target_link_libraries(hybridsim_${harness}_fuzz PRIVATE hybridsim_cli)
endforeach()

# One fuzz test per target, label `fuzz` (ctest -L '^fuzz$'; the label
# `fuzz_replay` of the corpus replay would match a bare `-L fuzz` too).
# Seeds: the target's corpus and its replayed regressions (libFuzzer runs
# every seed first, so a regression fails at once); new inputs go to the
# build tree's work/<harness>/corpus. A crashing input is written to
# work/<harness>/artifacts/ and libFuzzer prints its path ("Test unit written
# to ...") before the test fails.
function(hybrid_fuzz_test harness seeds dict max_len)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${harness})
  file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
  add_test(NAME fuzz.hybridsim_${harness}
           COMMAND hybridsim_${harness}_fuzz -max_total_time=${HYBRID_FUZZ_SECONDS} -timeout=30 -rss_limit_mb=2048
                   -max_len=${max_len} -dict=${CMAKE_CURRENT_SOURCE_DIR}/${dict} -print_final_stats=1
                   -artifact_prefix=${work}/artifacts/ ${work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/${seeds}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness}
           WORKING_DIRECTORY ${work})
  math(EXPR limit "${HYBRID_FUZZ_SECONDS} + 180")  # the seeds' first pass and the final merge
  set_tests_properties(fuzz.hybridsim_${harness} PROPERTIES LABELS fuzz TIMEOUT ${limit})
endfunction()

if(HYBRID_BUILD_TESTS)
  # The command line: argv words, fuzz/hybridsim.dict the option names.
  hybrid_fuzz_test(cli corpus hybridsim.dict 512)
  # The config parser: the first input byte picks the format ('J' JSON,
  # else TOML); fuzz/config.dict holds the keys.
  hybrid_fuzz_test(config config_corpus config.dict 2048)
endif()
