// Every built-in model says in words what its sets and maps are (hybridsim
// describe, docs/model_catalogue.md); the paper's models cite the paper's
// equation numbers, which appear in their descriptions as "(NN)".
#include <gtest/gtest.h>

#include <regex>

#include "hybrid/models/registry.hpp"

namespace {

TEST(ModelDescriptions, EveryBuiltInModelHasOne) {
  for (const auto& e : hybrid::models::catalogue()) {
    EXPECT_FALSE(hybrid::models::model_description(e.name).empty()) << e.name;
  }
  EXPECT_TRUE(hybrid::models::model_description("no_such_model").empty());
}

TEST(ModelDescriptions, PaperModelsCiteEquationNumbers) {
  const std::regex equation(R"(\((1[5-9]|[2-4][0-9])[a-h]?\))");  // (15) ... (48), (30b)
  for (const auto& e : hybrid::models::catalogue()) {
    const bool paper = e.name.find("pid") != std::string::npos || e.name.rfind("hdelta", 0) == 0;
    if (!paper) continue;
    EXPECT_TRUE(std::regex_search(hybrid::models::model_description(e.name), equation)) << e.name;
  }
}

}  // namespace
