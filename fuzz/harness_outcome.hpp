// What a fuzz harness did with its last input. A harness skips inputs that
// would only test the simulator's speed (long spans, `paper`, paths with a
// '/'); such an input in the regression corpus would replay as a pass
// without reaching the code it once crashed, so the replay driver
// (replay_main.cpp) refuses it. libFuzzer ignores the flag.
#pragma once

namespace hybrid_fuzz {

// Set to false on entry to LLVMFuzzerTestOneInput, to true just before the
// input is handed to the code under test.
inline bool last_input_exercised = false;

}  // namespace hybrid_fuzz
