#include "hybrid/simulation_options.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "hybrid/enum_names.hpp"
#include "hybrid/errors.hpp"
#include "hybrid/horizon.hpp"
#include "hybrid/simulation_result.hpp"

namespace hybrid {

namespace {
template <class T>
[[noreturn]] void bad(const char* field, T value, const char* requirement) {
  std::ostringstream os;
  os << field << " = " << value << " is invalid: " << requirement;
  throw InvalidArgument(os.str());
}
}  // namespace

void SimulationOptions::validate() const {
  if (!(rtol > 0.0) || !std::isfinite(rtol)) bad("rtol", rtol, "must be a finite number > 0");
  if (rtol >= 1.0) bad("rtol", rtol, "must be < 1");
  if (!(atol > 0.0) || !std::isfinite(atol)) bad("atol", atol, "must be a finite number > 0");
  if (!(max_step > 0.0)) bad("max_step", max_step, "must be > 0 (infinity for no limit)");
  if (max_internal_steps <= 0) bad("max_internal_steps", max_internal_steps, "must be > 0");
  if (interior_samples < 0) bad("interior_samples", interior_samples, "must be >= 0");
  if (set_tolerance && (!(*set_tolerance >= 0.0) || !std::isfinite(*set_tolerance))) {
    bad("set_tolerance", *set_tolerance, "must be a finite number >= 0");
  }
  if (!(output_step >= 0.0) || !std::isfinite(output_step)) {
    bad("output_step", output_step, "must be a finite number >= 0 (0: no output grid)");
  }
  if (zeno_jumps <= 0) bad("zeno_jumps", zeno_jumps, "must be > 0");
  // ∞ would make every run of zeno_jumps jumps "Zeno", however far apart.
  if (!(zeno_flow_time >= 0.0) || !std::isfinite(zeno_flow_time)) {
    bad("zeno_flow_time", zeno_flow_time, "must be a finite number >= 0");
  }
  if (!(max_state_magnitude > 0.0)) bad("max_state_magnitude", max_state_magnitude, "must be > 0");
  for (std::size_t k = 0; k < output_times.size(); ++k) {
    if (!std::isfinite(output_times[k]) || (k > 0 && output_times[k] < output_times[k - 1])) {
      bad("output_times", output_times[k], "must be finite and nondecreasing");
    }
  }
  if (!(jump_probability >= 0.0 && jump_probability <= 1.0)) {
    bad("jump_probability", jump_probability, "must be in [0, 1]");
  }
}

void Horizon::validate() const {
  if (!std::isfinite(t0)) bad("tspan start", t0, "must be finite");
  if (std::isnan(t)) bad("tspan end", t, "must be a number");
  if (!(t > t0)) {
    std::ostringstream os;
    os << "tspan [" << t0 << ", " << t << "] is " << (t < t0 ? "reversed" : "empty")
       << ": the end must be greater than the start";
    throw InvalidArgument(os.str());
  }
  if (j0 < 0) bad("jspan start", j0, "must be >= 0");
  if (std::isinf(t) && j == std::numeric_limits<long>::max()) {
    throw InvalidArgument("horizon is unbounded: give a finite tspan end or a jspan end");
  }
  if (j < j0) {
    std::ostringstream os;
    os << "jspan [" << j0 << ", " << j << "] is reversed: the end must be >= the start";
    throw InvalidArgument(os.str());
  }
}

namespace {

constexpr EnumName<TerminationCause> kTerminationCauses[] = {
    {TerminationCause::t_reached, "t_reached"},           {TerminationCause::j_reached, "j_reached"},
    {TerminationCause::left_C_and_D, "left_C_and_D"},     {TerminationCause::state_not_finite, "state_not_finite"},
    {TerminationCause::solver_failure, "solver_failure"}, {TerminationCause::zeno_suspected, "zeno_suspected"},
    {TerminationCause::cancelled, "cancelled"},           {TerminationCause::model_error, "model_error"},
};

}  // namespace

std::string_view to_string(TerminationCause cause) { return name_of<TerminationCause>(kTerminationCauses, cause); }

TerminationCause termination_cause_from_string(std::string_view name) {
  return value_of<TerminationCause>(kTerminationCauses, name, "termination cause");
}

}  // namespace hybrid
