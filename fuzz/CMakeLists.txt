# Fuzzing of hybridsim's command line and config parser (docs/user_guide.md,
# "Developer checks"). Two parts:
#  - in every build with tests, the regression corpus fuzz/regressions/{cli,config}
#    is replayed through the fuzz harnesses by a plain main (replay_main.cpp),
#    one CTest test per file (fuzz.replay.<harness>.<file>, label fuzz_replay):
#    an input that once crashed fails the normal suite if it crashes again;
#  - with HYBRID_BUILD_FUZZ=ON and clang, the libFuzzer targets themselves
#    (libfuzzer_targets.cmake).
# fuzz/regressions/pending/ holds inputs that still fail on this branch:
# they are not replayed (and not seeded) until the fix is merged.

if(HYBRID_BUILD_TESTS)
  foreach(harness cli config)
    add_executable(hybridsim_${harness}_replay hybridsim_${harness}_fuzz.cpp replay_main.cpp)
    target_link_libraries(hybridsim_${harness}_replay PRIVATE hybridsim_cli)

    file(GLOB inputs LIST_DIRECTORIES false CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness}/*)
    if(NOT inputs)
      message(FATAL_ERROR "fuzz/regressions/${harness}/ is empty: the replay would test nothing")
    endif()
    foreach(input ${inputs})
      get_filename_component(name ${input} NAME)
      # The name becomes a test name (tests/repo/test_names_are_readable.sh):
      # rename libFuzzer's crash-<sha1> after what the input does.
      if(NOT name MATCHES "^[a-z0-9_]+$")
        message(FATAL_ERROR "fuzz/regressions/${harness}/${name}: name regression inputs with [a-z0-9_] only")
      endif()
      # A folder of its own: the cli harness may write --out files into it.
      set(work ${CMAKE_CURRENT_BINARY_DIR}/replay/${harness}/${name})
      file(MAKE_DIRECTORY ${work})
      add_test(NAME fuzz.replay.${harness}.${name} COMMAND hybridsim_${harness}_replay ${input}
               WORKING_DIRECTORY ${work})
      set_tests_properties(fuzz.replay.${harness}.${name} PROPERTIES LABELS fuzz_replay TIMEOUT 120)
    endforeach()
  endforeach()

  # The driver itself: an input the harness skips (`paper` is never run)
  # must fail the replay, else a corpus entry could pass without testing anything.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/replay/selftest/skipped_input "paper\n")
  add_test(NAME fuzz.replay.selftest.skipped_input_fails
           COMMAND hybridsim_cli_replay ${CMAKE_CURRENT_BINARY_DIR}/replay/selftest/skipped_input
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/replay/selftest)
  set_tests_properties(fuzz.replay.selftest.skipped_input_fails
                       PROPERTIES LABELS fuzz_replay PASS_REGULAR_EXPRESSION "FAILED: .*: skipped by the harness")
endif()

if(HYBRID_BUILD_FUZZ)
  include(${CMAKE_CURRENT_SOURCE_DIR}/libfuzzer_targets.cmake)
endif()
