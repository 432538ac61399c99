#include "hybridsim/publish_record_text.hpp"

#include <nlohmann/json.hpp>

namespace hybridsim {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kVersion = 2;

bool printable_ascii(unsigned char c) { return c >= 0x20 && c < 0x7F; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

json path_json(const fs::path& p) { return encode_path_bytes(p.native()); }

// A path member: a string that decodes to a non-empty path without NUL.
std::optional<fs::path> path_of(const json& j) {
  if (!j.is_string()) return std::nullopt;
  const auto bytes = decode_path_bytes(j.get<std::string>());
  if (!bytes || bytes->empty() || bytes->find('\0') != std::string::npos) return std::nullopt;
  return fs::path(*bytes);
}

std::optional<fs::path> member_path(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? std::nullopt : path_of(*it);
}

}  // namespace

std::string encode_path_bytes(const std::string& bytes) {
  static const char* digits = "0123456789ABCDEF";
  std::string out;
  out.reserve(bytes.size());
  for (const char ch : bytes) {
    const auto c = static_cast<unsigned char>(ch);
    if (printable_ascii(c) && c != '%') {
      out.push_back(ch);
    } else {
      out += {'%', digits[c >> 4], digits[c & 0xF]};
    }
  }
  return out;
}

std::optional<std::string> decode_path_bytes(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      if (!printable_ascii(static_cast<unsigned char>(text[i]))) return std::nullopt;  // never written so
      out.push_back(text[i]);
      continue;
    }
    const int hi = i + 1 < text.size() ? hex_value(text[i + 1]) : -1;
    const int lo = i + 2 < text.size() ? hex_value(text[i + 2]) : -1;
    if (hi < 0 || lo < 0) return std::nullopt;
    out.push_back(static_cast<char>(hi * 16 + lo));
    i += 2;
  }
  return out;
}

std::string publish_record_text(const PublishRecordContents& record) {
  json prepares = json::array(), files = json::array();
  for (const fs::path& p : record.prepares) prepares.push_back(path_json(p));
  for (const auto& f : record.files)
    files.push_back({{"temporary", path_json(f.temporary)}, {"target", path_json(f.target)}});
  // Every string is printable ASCII by now: dump() cannot meet invalid UTF-8.
  return json{
      {"libhybrid_publish", kVersion}, {"commit", path_json(record.commit)}, {"prepares", prepares}, {"files", files}}
      .dump();
}

std::optional<PublishRecordContents> parse_publish_record(const std::string& text) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  const auto version = j.find("libhybrid_publish");
  if (version == j.end() || !version->is_number_integer() || version->get<long long>() != kVersion) return std::nullopt;
  PublishRecordContents record;
  const auto commit = member_path(j, "commit");
  if (!commit) return std::nullopt;
  record.commit = *commit;
  const auto prepares = j.find("prepares"), files = j.find("files");
  if (prepares == j.end() || !prepares->is_array() || files == j.end() || !files->is_array() || files->empty()) {
    return std::nullopt;
  }
  for (const json& p : *prepares) {
    const auto path = path_of(p);
    if (!path) return std::nullopt;
    record.prepares.push_back(*path);
  }
  for (const json& f : *files) {
    if (!f.is_object()) return std::nullopt;
    const auto temporary = member_path(f, "temporary"), target = member_path(f, "target");
    if (!temporary || !target) return std::nullopt;
    record.files.push_back({*temporary, *target});
  }
  return record;
}

}  // namespace hybridsim
