// The model catalogue: lookup by name, parameters, validation.
#include <gtest/gtest.h>

#include "arc_assertions.hpp"
#include "hybrid/errors.hpp"
#include "hybrid/models/registry.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace hybrid {
namespace {

TEST(Registry, FindsTheBouncingBallWithItsParameters) {
  auto m = models::make_model("bouncing_ball");
  EXPECT_EQ(m->dim(), 2);
  EXPECT_EQ(m->component_names(), (std::vector<std::string>{"height", "velocity"}));
  const auto params = m->parameters();
  ASSERT_EQ(params.size(), 2u);
  EXPECT_EQ(params[0].name, "gravity");
  EXPECT_EQ(params[0].value, 9.81);
  m->set_parameter("restitution", 0.5);
  EXPECT_EQ(m->parameters()[1].value, 0.5);
}

TEST(Registry, RejectsUnknownNamesAndBadValues) {
  EXPECT_THROW(models::make_model("no_such_model"), InvalidArgument);
  auto m = models::make_model("bouncing_ball");
  EXPECT_THROW(m->set_parameter("mass", 1.0), InvalidArgument);
  EXPECT_THROW(m->set_parameter("gravity", -1.0), InvalidArgument);  // the model's validate()
  EXPECT_THROW(m->set_parameter("restitution", 1.5), InvalidArgument);
  EXPECT_THROW(m->set_parameter("gravity", NAN), InvalidArgument);
  EXPECT_EQ(m->parameters()[0].value, 9.81);  // a rejected value leaves the model unchanged
}

TEST(Registry, EveryCatalogueEntryRunsFromItsDefaultState) {
  CvodeIntegrator cvode;
  for (const auto& e : models::catalogue()) {
    auto m = models::make_model(e.name);
    const auto x0 = m->default_initial_state();
    ASSERT_EQ(static_cast<int>(x0.size()), m->dim()) << e.name;
    if (const auto relay = m->relay()) {
      // Relay inclusions are time-stepped; the event-driven path refuses them.
      EXPECT_THROW(m->simulate(x0, Horizon{.t = 0.5}, {}, cvode), InvalidArgument) << e.name;
      const auto r = simulate_moreau(*relay, x0, Horizon{.t = 0.5, .j = 5}, {.h = 1e-3});
      EXPECT_EQ(r.simulation.cause, TerminationCause::t_reached) << e.name << ": " << r.simulation.message;
      EXPECT_NEAR(r.simulation.arc.end_time().t, 0.5, 1e-12) << e.name;
      continue;
    }
    const auto r = m->simulate(x0, Horizon{.t = 0.5, .j = 5}, {}, cvode);
    EXPECT_GE(r.arc.size(), 1u) << e.name;
    EXPECT_FALSE(r.message.empty()) << e.name;
    test_support::expect_arc_invariants(r, m->erased());
  }
}

TEST(Registry, WrongNumberOfComponentsIsAnError) {
  CvodeIntegrator cvode;
  auto m = models::make_model("bouncing_ball");
  const std::vector<double> x0{1.0};
  EXPECT_THROW(m->simulate(x0, Horizon{.t = 1.0}, {}, cvode), InvalidArgument);
}

}  // namespace
}  // namespace hybrid
