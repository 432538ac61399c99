// Options and horizons validate with messages that name the field.
#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/errors.hpp"
#include "hybrid/horizon.hpp"
#include "hybrid/simulation_options.hpp"
#include "hybrid/simulation_result.hpp"

namespace hybrid {
namespace {

std::string message_of(auto&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(Options, DefaultsAreValid) {
  EXPECT_NO_THROW(SimulationOptions{}.validate());
  EXPECT_NO_THROW((Horizon{.t = 1.0}.validate()));
}

TEST(Options, BadFieldsAreNamed) {
  EXPECT_NE(message_of([] { SimulationOptions{.rtol = -1.0}.validate(); }).find("rtol"), std::string::npos);
  EXPECT_NE(message_of([] { SimulationOptions{.atol = NAN}.validate(); }).find("atol"), std::string::npos);
  EXPECT_NE(message_of([] { SimulationOptions{.max_step = 0.0}.validate(); }).find("max_step"), std::string::npos);
  EXPECT_NE(message_of([] { SimulationOptions{.interior_samples = -1}.validate(); }).find("interior_samples"),
            std::string::npos);
  EXPECT_NE(message_of([] { SimulationOptions{.zeno_jumps = 0}.validate(); }).find("zeno_jumps"), std::string::npos);
}

TEST(Options, HorizonErrors) {
  EXPECT_NE(message_of([] { Horizon{.t0 = 2.0, .t = 1.0}.validate(); }).find("reversed"), std::string::npos);
  EXPECT_NE(message_of([] { Horizon{.t0 = 1.0, .t = 1.0}.validate(); }).find("empty"), std::string::npos);
  EXPECT_NE(message_of([] { Horizon{}.validate(); }).find("unbounded"), std::string::npos);
  EXPECT_NE(message_of([] { Horizon{.t = 1.0, .j0 = 3, .j = 2}.validate(); }).find("jspan"), std::string::npos);
}

TEST(Options, TerminationCauseNamesRoundTrip) {
  for (auto c : {TerminationCause::t_reached, TerminationCause::j_reached, TerminationCause::left_C_and_D,
                 TerminationCause::state_not_finite, TerminationCause::solver_failure, TerminationCause::zeno_suspected,
                 TerminationCause::cancelled, TerminationCause::model_error}) {
    EXPECT_EQ(termination_cause_from_string(to_string(c)), c);
  }
  EXPECT_THROW(termination_cause_from_string("done"), InvalidArgument);
}

}  // namespace
}  // namespace hybrid
