// One registration path (models/src/builtin_models.hpp): the built-in
// models and certificates register through plugin::Registrar like a
// plugin's; kebab-case names with the old snake_case spellings as aliases;
// one name and one summary per model; a model whose sets read past its
// state is refused when it is built. Expected names: the catalogue of
// before the rename (docs/model_catalogue.md at the previous commit).
#include <gtest/gtest.h>

#include <regex>

#include "hybrid/errors.hpp"
#include "hybrid/models/registry.hpp"

namespace hybrid {
namespace {

const std::vector<std::pair<std::string, std::string>> kRenamed{{"bouncing-ball", "bouncing_ball"},
                                                                {"reset-everywhere", "reset_everywhere"},
                                                                {"ramp-reset", "ramp_reset"},
                                                                {"empty-sets", "empty_sets"},
                                                                {"sign-flip", "sign_flip"},
                                                                {"constant-flow", "constant_flow"},
                                                                {"branching-reset", "branching_reset"},
                                                                {"quadratic-blowup", "quadratic_blowup"}};

TEST(Registration, EveryBuiltInNameIsKebabCase) {
  const std::regex kebab("[a-z0-9]+(-[a-z0-9]+)*");
  const auto all = models::catalogue();
  ASSERT_EQ(all.size(), 21u);  // 20, and sample-and-hold (issue 14)
  for (const auto& e : all) EXPECT_TRUE(std::regex_match(e.name, kebab)) << e.name;
}

TEST(Registration, OldSpellingsAreAliasesOfTheKebabCaseNames) {
  for (const auto& [name, old] : kRenamed) {
    EXPECT_EQ(models::canonical_model_name(old), name);
    EXPECT_EQ(models::canonical_model_name(name), name);
    const auto m = models::make_model(old);
    EXPECT_EQ(m->name(), name) << "an alias builds the model under its catalogue name";
    EXPECT_EQ(models::model_description(old), models::model_description(name));
    bool listed = false;
    for (const auto& e : models::catalogue()) {
      EXPECT_NE(e.name, old) << "an alias is not a model of its own";
      if (e.name == name) listed = e.aliases == std::vector<std::string>{old};
    }
    EXPECT_TRUE(listed) << name << " lists its alias " << old;
  }
  EXPECT_EQ(models::canonical_model_name("no_such_model"), "no_such_model");
}

TEST(Registration, UnknownModelListsTheCanonicalNames) {
  try {
    models::make_model("no_such_model");
    FAIL();
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("unknown model 'no_such_model' (known: bouncing-ball, reset-everywhere, ", 0), 0u) << what;
    EXPECT_EQ(what.find("bouncing_ball"), std::string::npos) << what;
  }
}

TEST(Registration, OneNameAndOneSummaryPerModel) {
  for (const auto& e : models::catalogue()) {
    const auto m = models::make_model(e.name);
    EXPECT_EQ(m->name(), e.name);
    EXPECT_EQ(m->summary(), e.summary) << e.name;
    EXPECT_FALSE(models::model_description(e.name).empty()) << e.name;
  }
}

TEST(Registration, PaperCertificatesAreRegisteredWithTheirModels) {
  std::vector<std::string> names;
  for (const auto& c : models::certificates()) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"V25", "Vbar27", "Vhat35", "Vinf37", "Ve47"}));
  for (const auto& c : models::certificates()) {
    EXPECT_TRUE(models::is_builtin_certificate(c.name));
    EXPECT_TRUE(c.sampling) << c.name;
    for (const auto& model_name : c.models) {
      const auto m = models::make_model(model_name);
      const plugin::CertificateFunctions f = c.bind(*m);  // typed: no parameter parsed back by name
      ASSERT_TRUE(f.value) << c.name << " on " << model_name;
      EXPECT_TRUE(c.dim == m->dim() || (c.leading_components && c.dim < m->dim())) << c.name << " on " << model_name;
      const auto s = c.sampling(*m, -1.0);
      EXPECT_EQ(s.lo.size(), static_cast<std::size_t>(m->dim()));
      // c = 2 (kp kd - ki) of (26) at Table 1's gains (3, 4, 6.4).
      EXPECT_DOUBLE_EQ(s.rate_constant, 2.0 * (3.0 * 6.4 - 4.0)) << c.name;
      EXPECT_DOUBLE_EQ(c.sampling(*m, 0.5).rate_constant, 0.5);
    }
    // Bound to a model it is not stated for, it refuses by name.
    EXPECT_THROW(c.bind(*models::make_model("bouncing-ball")), InvalidArgument) << c.name;
  }
  EXPECT_EQ(models::find_certificate("Vnone"), nullptr);
}

// Sets that name component 3 of a 1-dimensional state (unchecked indices:
// the compile-time check only sees constants given with the dimension).
struct ReadsPastItsState {
  static constexpr int dim = 1;
  int component = 3;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Ones(); }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return at_least(0, 0.0); }
  StateSet jump_set() const { return at_least(0, 1.0) && at_most(component, 2.0); }
};

TEST(Registration, AModelWhoseSetsReadPastItsStateIsRefusedWhenBuilt) {
  plugin::Registrar r;
  r.add_model<ReadsPastItsState>("reads-past", "D names x[3] of a 1-dimensional state", {}, {0.0});
  try {
    r.models.front().make();
    FAIL() << "the model was built";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "model reads-past: jump set D reads component 3 (atom 'x[3] <= 2'), but the state has 1 component");
  }
  ReadsPastItsState fits;
  fits.component = 0;
  r.add_model<ReadsPastItsState>("fits", "the same with x[0]", {}, {0.0}, fits);
  EXPECT_NO_THROW(r.models.back().make());
}

TEST(Registration, APluginAliasIsATakenName) {
  plugin::Registrar r;
  r.add_model<ReadsPastItsState>("clash", "x", {}, {0.0}, ReadsPastItsState{.component = 0}).with_alias("ramp_reset");
  try {
    models::add_plugin_entries(r, "libclash.so");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "plugin libclash.so: model name 'ramp_reset' is already taken");
  }
  EXPECT_THROW(models::make_model("clash"), InvalidArgument);  // nothing of that plugin was added
}

}  // namespace
}  // namespace hybrid
