// Text files beside motion files (see text_file.h).
#include "training/data/readers/text_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "platform/regular_file.h"

namespace t2mx::data {
namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  size_t begin = 0;
  size_t end = s.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(s[begin]))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(s[end - 1]))) --end;
  return s.substr(begin, end - begin);
}

bool parse_seconds(const std::string& field, double* value) {
  const std::string t = trim(field);
  if (t.empty()) {
    *value = 0.0;
    return true;
  }
  char* end = nullptr;
  *value = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

Result<std::vector<std::string>> read_text_lines(const std::string& path) {
  Result<std::string> text = platform::read_regular_file(path.c_str(), kMaxTextFileBytes);
  if (!text.ok()) {
    if (text.status().code() == StatusCode::kNotFound) {
      return Status::error(StatusCode::kNotFound, "%s: no such file", path.c_str());
    }
    return text.status();
  }
  std::vector<std::string> lines;
  std::size_t begin = 0;
  int number = 1;
  const std::string& bytes = text.value();
  while (begin < bytes.size()) {
    std::size_t end = bytes.find('\n', begin);
    if (end == std::string::npos) end = bytes.size();
    const std::string raw = bytes.substr(begin, end - begin);
    // A NUL would end the caption early wherever it is stored (the packed dataset keeps
    // NUL-separated strings): refuse the file, naming the line, rather than store it.
    if (raw.find('\0') != std::string::npos) {
      return Status::error(StatusCode::kInvalidFile, "%s: line %d holds a NUL byte", path.c_str(),
                           number);
    }
    const std::string line = trim(raw);
    if (!line.empty()) lines.push_back(line);
    begin = end + 1;
    ++number;
  }
  return lines;
}

Result<CaptionLine> parse_caption_line(const std::string& line) {
  CaptionLine out;
  std::vector<std::string> fields;
  size_t begin = 0;
  while (true) {
    const size_t hash = line.find('#', begin);
    fields.push_back(
        line.substr(begin, hash == std::string::npos ? std::string::npos : hash - begin));
    if (hash == std::string::npos) break;
    begin = hash + 1;
  }
  out.caption = trim(fields[0]);
  if (out.caption.empty()) {
    return Status::error(StatusCode::kInvalidFile, "caption line has an empty caption");
  }
  if (fields.size() >= 3 && !parse_seconds(fields[2], &out.start_seconds)) {
    return Status::error(StatusCode::kInvalidFile, "caption line: start '%s' is not a number",
                         fields[2].c_str());
  }
  if (fields.size() >= 4 && !parse_seconds(fields[3], &out.end_seconds)) {
    return Status::error(StatusCode::kInvalidFile, "caption line: end '%s' is not a number",
                         fields[3].c_str());
  }
  if (std::isnan(out.start_seconds)) out.start_seconds = 0.0;
  if (std::isnan(out.end_seconds)) out.end_seconds = 0.0;
  return out;
}

std::string caption_of(const std::string& line) {
  return trim(line.substr(0, line.find('#')));
}

std::string find_text_file(const std::string& root, const std::string& motion_path) {
  const fs::path file(motion_path);
  fs::path beside = file;
  beside.replace_extension(".txt");
  if (is_file(beside)) return beside.string();

  const fs::path root_path = fs::path(root).lexically_normal();
  const fs::path stop = root_path.has_parent_path() ? root_path.parent_path() : root_path;
  static const char* const kTextFolders[] = {"texts", "texts/semantic_labels"};
  for (fs::path ancestor = file.parent_path(); !ancestor.empty();
       ancestor = ancestor.parent_path()) {
    const fs::path below = file.lexically_relative(ancestor);
    std::vector<fs::path> parts(below.begin(), below.end());
    for (const char* folder : kTextFolders) {
      for (size_t drop = 1; drop < parts.size(); ++drop) {
        fs::path candidate = ancestor / folder;
        for (size_t i = drop; i < parts.size(); ++i) candidate /= parts[i];
        candidate.replace_extension(".txt");
        if (is_file(candidate)) return candidate.string();
      }
    }
    if (ancestor.lexically_normal() == stop || ancestor == ancestor.parent_path()) break;
  }
  return "";
}

int count_words(const std::string& text) {
  int words = 0;
  bool in_word = false;
  for (unsigned char c : text) {
    const bool space = std::isspace(c) != 0;
    if (!space && !in_word) ++words;
    in_word = !space;
  }
  return words;
}

}  // namespace t2mx::data
