// Result files are JSON, which is UTF-8; the names in them come from
// plugins, which may return any bytes. json_text() must write such a name
// (as U+FFFD, the replacement character) instead of throwing after the
// run, and leave every number exact.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "hybridsim/json_text.hpp"

namespace {

TEST(JsonText, InvalidUtf8NameIsReplacedNotThrown) {
  nlohmann::json j;
  j["model"] = std::string("caf\xe9");  // Latin-1 e-acute: not UTF-8
  j["t_end"] = 0.1;
  EXPECT_THROW((void)j.dump(), nlohmann::json::type_error);  // what the result files did before
  std::string text;
  ASSERT_NO_THROW(text = hybridsim::json_text(j));
  EXPECT_NE(text.find("caf\xEF\xBF\xBD"), std::string::npos) << text;
  EXPECT_EQ(nlohmann::json::parse(text)["t_end"].get<double>(), 0.1);  // the number round-trips exactly
}

TEST(JsonText, Utf8NamesAreWrittenAsTheyAre) {
  const nlohmann::json j = {{"model", "Réglage-\xCE\xB4"}};
  EXPECT_EQ(nlohmann::json::parse(hybridsim::json_text(j))["model"], "Réglage-\xCE\xB4");
}

}  // namespace
