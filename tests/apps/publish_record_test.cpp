// Issue 17, item 1: a run's CSV and summary are published as a consistent
// pair even when the process is killed between the two renames. These tests
// build, file by file, what a process killed at each step of
// publish_record.hpp leaves on disk, and check that the next reader finds
// the pair whole: the new pair once the commit record exists (the commit
// point of the protocol), the old pair before it, and no temporary or
// record left either way. (End to end, with real SIGKILLs at random times:
// tests/faults/signals.sh.)
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hybridsim/atomic_output.hpp"
#include "hybridsim/publish_record.hpp"
#include "hybridsim/publish_record_text.hpp"

namespace {

namespace fs = std::filesystem;
using hybridsim::PublishEntry;
using hybridsim::PublishRecord;
using hybridsim::recover_before_reading;
using hybridsim::temporary_for;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::absolute(fs::path("publish_record_test") / (name + "." + std::to_string(getpid())));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> names_in(const fs::path& d) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The old pair in place and the new pair complete under temporary names:
// the state after step 1.
std::vector<PublishEntry> old_pair_and_new_temporaries(const fs::path& csv, const fs::path& json) {
  put(csv, "old csv\n");
  put(json, "old json\n");
  const PublishEntry c{temporary_for(csv), csv}, j{temporary_for(json), json};
  put(c.temporary, "new csv\n");
  put(j.temporary, "new json\n");
  return {c, j};
}

TEST(PublishRecord, KilledBetweenTheTwoRenamesTheReaderFinishesThePair) {
  const fs::path d = fresh_dir("between");
  const auto entries = old_pair_and_new_temporaries(d / "x.csv", d / "x.json");
  {
    const PublishRecord record(entries);  // committed
    fs::rename(entries[0].temporary, entries[0].target);
  }                                              // "killed": never retired, the commit record stays
  ASSERT_EQ(bytes(d / "x.json"), "old json\n");  // the mix that the record repairs
  recover_before_reading(d / "x.csv");
  EXPECT_EQ(bytes(d / "x.csv"), "new csv\n");
  EXPECT_EQ(bytes(d / "x.json"), "new json\n");
  EXPECT_EQ(names_in(d), (std::vector<std::string>{"x.csv", "x.json"}));
}

TEST(PublishRecord, KilledBeforeTheCommitRecordTheOldPairStays) {
  const fs::path d = fresh_dir("before");
  old_pair_and_new_temporaries(d / "x.csv", d / "x.json");  // no record: killed in step 1
  recover_before_reading(d / "x.csv");
  EXPECT_EQ(bytes(d / "x.csv"), "old csv\n");
  EXPECT_EQ(bytes(d / "x.json"), "old json\n");
  EXPECT_EQ(names_in(d), (std::vector<std::string>{"x.csv", "x.json"}));
}

// CSV and summary in two folders: the prepare record in the summary's
// folder names the commit record in the CSV's folder.
TEST(PublishRecord, TwoFoldersCommittedIsFinishedFromEitherFolder) {
  const fs::path a = fresh_dir("two_a"), b = fresh_dir("two_b");
  const auto entries = old_pair_and_new_temporaries(a / "x.csv", b / "x.json");
  { const PublishRecord record(entries); }  // killed right after the commit point
  recover_before_reading(b / "x.json");     // the summary's folder first
  EXPECT_EQ(bytes(a / "x.csv"), "new csv\n");
  EXPECT_EQ(bytes(b / "x.json"), "new json\n");
  EXPECT_EQ(names_in(a), std::vector<std::string>{"x.csv"});
  EXPECT_EQ(names_in(b), std::vector<std::string>{"x.json"});
}

TEST(PublishRecord, TwoFoldersPreparedButNotCommittedIsDiscarded) {
  const fs::path a = fresh_dir("prep_a"), b = fresh_dir("prep_b");
  const auto entries = old_pair_and_new_temporaries(a / "x.csv", b / "x.json");
  // The prepare record as PublishRecord writes it (format in the header),
  // its commit record never written: killed between the two.
  hybridsim::PublishRecordContents record;
  const fs::path prepare = b / ".hybridsim-prepare.1-1";
  record.commit = a / ".hybridsim-commit.1-1";
  record.prepares = {prepare};
  for (const PublishEntry& e : entries) record.files.push_back({e.temporary, e.target});
  put(prepare, hybridsim::publish_record_text(record));
  recover_before_reading(b / "x.json");
  recover_before_reading(a / "x.csv");
  EXPECT_EQ(bytes(a / "x.csv"), "old csv\n");
  EXPECT_EQ(bytes(b / "x.json"), "old json\n");
  EXPECT_EQ(names_in(a), std::vector<std::string>{"x.csv"});
  EXPECT_EQ(names_in(b), std::vector<std::string>{"x.json"});
}

// A live writer's temporary is locked: a reader must not take it for the
// leftover of a killed one (the same process, another open file: flock
// locks conflict between open files, not only between processes).
TEST(PublishRecord, LiveWritersTemporaryIsKept) {
  const fs::path d = fresh_dir("live");
  hybridsim::PendingOutput pending((d / "x.png").string(), /*named=*/true);
  recover_before_reading(d / "x.png");
  EXPECT_TRUE(fs::exists(pending.temporary_path()));
}

// Files that merely look like ours are not touched: only the exact
// temporary pattern, and only records that parse as ours.
TEST(PublishRecord, UsersLookAlikeFilesAreLeftAlone) {
  const fs::path d = fresh_dir("lookalike");
  for (const char* name : {".x.csv.tmp", ".x.csv.12-3.tmp.csv", ".hybridsim-commit.notes"}) put(d / name, "mine\n");
  recover_before_reading(d / "x.csv");
  EXPECT_EQ(names_in(d), (std::vector<std::string>{".hybridsim-commit.notes", ".x.csv.12-3.tmp.csv", ".x.csv.tmp"}));
}

TEST(PublishRecord, TemporaryNamePattern) {
  EXPECT_TRUE(hybridsim::is_hybridsim_temporary(temporary_for("d/x.csv").filename().string()));
  EXPECT_TRUE(hybridsim::is_hybridsim_temporary(".x.hybridsim-1-0.tmp"));
  EXPECT_FALSE(hybridsim::is_hybridsim_temporary("x.hybridsim-1-0.tmp"));  // not hidden
  EXPECT_FALSE(hybridsim::is_hybridsim_temporary(".x.hybridsim-a-0.tmp"));
}

// A publish of two files through the public API leaves only the two files.
TEST(PublishRecord, PublishTogetherLeavesNoRecord) {
  const fs::path d = fresh_dir("together");
  hybridsim::PendingOutput csv((d / "x.csv").string()), json((d / "x.json").string());
  csv.stream() << "c\n";
  json.stream() << "j\n";
  hybridsim::publish_together({&csv, &json});
  EXPECT_EQ(names_in(d), (std::vector<std::string>{"x.csv", "x.json"}));
  EXPECT_EQ(bytes(d / "x.json"), "j\n");
}

// A Linux path is any bytes but NUL, JSON text is UTF-8: the record keeps
// the bytes percent-encoded, so a pair named in Latin-1 is published and
// finished like any other (the CI fuzzer's input that threw here was a
// summary named "e.json" followed by 0xFF bytes).
TEST(PublishRecord, PathBytesSurviveTheRecord) {
  std::string all;
  for (int c = 1; c < 256; ++c) all.push_back(static_cast<char>(c));
  const std::string encoded = hybridsim::encode_path_bytes(all);
  for (const char c : encoded) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << int(c);
  EXPECT_EQ(hybridsim::decode_path_bytes(encoded), all);
  EXPECT_EQ(hybridsim::encode_path_bytes("/d/x 1.csv"), "/d/x 1.csv");  // printable ASCII reads as itself
  EXPECT_EQ(hybridsim::encode_path_bytes("a%\xff"), "a%25%FF");
  for (const char* bad : {"%", "%4", "%G0", "a\n"}) EXPECT_FALSE(hybridsim::decode_path_bytes(bad)) << bad;
}

TEST(PublishRecord, NonUtf8NamesKilledBetweenTheRenamesAreFinished) {
  const fs::path d = fresh_dir("latin1");
  const auto entries = old_pair_and_new_temporaries(d / "caf\xe9.csv", d / "e.json\xff\xff");
  {
    const PublishRecord record(entries);
    fs::rename(entries[0].temporary, entries[0].target);
  }
  recover_before_reading(d / "caf\xe9.csv");
  EXPECT_EQ(bytes(d / "e.json\xff\xff"), "new json\n");
  EXPECT_EQ(names_in(d), (std::vector<std::string>{"caf\xe9.csv", "e.json\xff\xff"}));
}

// Records of the right names but the wrong shape (another version, a
// member of the wrong type, truncated) are not ours: recovery leaves them
// and every file alone, and does not throw.
TEST(PublishRecord, MalformedRecordsAreLeftAlone) {
  const fs::path d = fresh_dir("malformed");
  put(d / "x.csv", "old csv\n");
  const std::vector<std::string> records = {
      R"({"libhybrid_publish": 1, "commit": "/c", "prepares": [], "files": []})",
      R"({"libhybrid_publish": "2", "commit": "/c", "prepares": [], "files": [{"temporary": "/t", "target": "/u"}]})",
      R"({"libhybrid_publish": 2, "commit": 5, "prepares": [], "files": [{"temporary": "/t", "target": "/u"}]})",
      R"({"libhybrid_publish": 2, "commit": "/c", "prepares": [7], "files": [{"temporary": "/t", "target": "/u"}]})",
      R"({"libhybrid_publish": 2, "commit": "/c", "prepares": [], "files": [{"temporary": 1, "target": "/u"}]})",
      R"({"libhybrid_publish": 2, "commit": "/c", "prepares": [], "files": ["/t"]})",
      R"({"libhybrid_publish": 2, "commit": "/c", "prepares": [], "files": [{"temporary": "%Z", "target": "/u"}]})",
      R"({"libhybrid_publish": 2, "commit": "/c", "prepares": [], "files": [{"temporary": "/t")",
      R"([1, 2])"};
  for (std::size_t k = 0; k < records.size(); ++k) {
    EXPECT_FALSE(hybridsim::parse_publish_record(records[k])) << records[k];
    put(d / (".hybridsim-commit.9-" + std::to_string(k)), records[k]);
    put(d / (".hybridsim-prepare.9-" + std::to_string(k)), records[k]);
  }
  const auto before = names_in(d);
  EXPECT_NO_THROW(recover_before_reading(d / "x.csv"));
  EXPECT_EQ(names_in(d), before);
  EXPECT_EQ(bytes(d / "x.csv"), "old csv\n");
}

}  // namespace
