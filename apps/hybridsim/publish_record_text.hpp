#pragma once
// The text of a publish record (publish_record.hpp): what a killed process
// leaves for the next one to finish, so it must name its paths exactly.
// JSON strings must be UTF-8, but a Linux path is any bytes but NUL, so each
// path is written percent-encoded: every byte outside printable ASCII, and
// '%' itself, as %XX. A path of printable ASCII reads as itself.
//
//   {"libhybrid_publish": 2, "commit": PATH, "prepares": [PATH...],
//    "files": [{"temporary": PATH, "target": PATH}...]}
//
// parse_publish_record() returns nothing for any text that is not such a
// record, whole and well-formed (another program's file, version 1, a
// truncated or hand-edited record): recovery leaves those alone.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hybridsim {

struct PublishRecordContents {
  struct File {
    std::filesystem::path temporary;
    std::filesystem::path target;
  };
  std::filesystem::path commit;
  std::vector<std::filesystem::path> prepares;
  std::vector<File> files;
};

std::string publish_record_text(const PublishRecordContents& record);
std::optional<PublishRecordContents> parse_publish_record(const std::string& text);

// The percent-encoding above, exposed for tests.
std::string encode_path_bytes(const std::string& bytes);
std::optional<std::string> decode_path_bytes(const std::string& text);

}  // namespace hybridsim
