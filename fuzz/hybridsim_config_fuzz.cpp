// libFuzzer target for `hybridsim run --config FILE`'s parser: the first
// byte of the input picks the format ('J': JSON, anything else: TOML), the
// rest is the file's text, which goes through parse → schema → validation
// (hybridsim::parse_run_config, exactly what --config does before a run).
//
// It must never crash, hang or leak, and never throw anything but
// hybrid::InvalidArgument (which hybridsim reports as bad input, status 2;
// anything else would be an "internal error"). Two more properties:
//  - a refusal is one line that starts with the file's name;
//  - what the file parser accepts, the command line's own checks accept too
//    (the file is turned into the command line's texts, and those must
//    parse back: model, parameters, states, horizon, solver options).
// Nothing is simulated and nothing is written (output paths are only
// checked with stat/access).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "harness_outcome.hpp"
#include "hybrid/errors.hpp"
#include "hybridsim/run_config.hpp"
#include "hybridsim/run_setup.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "%s:\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hybrid_fuzz::last_input_exercised = false;
  // The fuzz run caps inputs itself (-max_len); this bound lets a replayed
  // regression input be large (deep nesting, long arrays) yet keeps a stray
  // huge seed from stalling the fuzzer.
  if (size == 0 || size > (std::size_t{1} << 20)) return 0;
  hybrid_fuzz::last_input_exercised = true;
  const bool json = data[0] == 'J';
  const std::string file = json ? "fuzz.json" : "fuzz.toml";
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  hybridsim::RunArguments a;
  try {
    a = hybridsim::parse_run_config(text, json ? hybridsim::ConfigFormat::json : hybridsim::ConfigFormat::toml, file);
  } catch (const hybrid::InvalidArgument& e) {
    const std::string m = e.what();
    if (m.find('\n') != std::string::npos || m.find('\r') != std::string::npos) fail("message is not one line", m);
    if (m.rfind(file + ":", 0) != 0) fail("message does not start with the file name", m);
    return 0;
  } catch (const std::exception& e) {
    fail("not an InvalidArgument (hybridsim would report an internal error)", e.what());
  }
  try {
    const auto model = hybridsim::configured_model(a);
    hybridsim::initial_states(a, *model);
    hybridsim::run_horizon(a).validate();
    hybridsim::simulation_options(a, *model).validate();
    a.moreau.validate();
  } catch (const std::exception& e) {
    fail("the file was accepted but the command line's checks refuse its values", e.what());
  }
  return 0;
}
