// Command-line reading for t2mx-train (see arguments.h).
#include "training/cli/arguments.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace t2mx::train_cli {

std::vector<std::string> split_comma_list(const std::string& list) {
  std::vector<std::string> items;
  for (std::size_t start = 0; start <= list.size();) {
    std::size_t comma = list.find(',', start);
    if (comma == std::string::npos) comma = list.size();
    items.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return items;
}

std::string Arguments::get(const std::string& name, const std::string& fallback) const {
  const auto it = values.find(name);
  return it == values.end() ? fallback : it->second;
}

bool parse_arguments(int argc, char** argv, const std::vector<OptionSpec>& specs, Arguments* out,
                     std::string* error) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.size() < 2 || arg[0] != '-') {
      out->positional.push_back(arg);
      continue;
    }
    std::string value;
    bool inline_value = false;
    const size_t equals = arg.find('=');
    if (arg.rfind("--", 0) == 0 && equals != std::string::npos) {
      value = arg.substr(equals + 1);
      arg = arg.substr(0, equals);
      inline_value = true;
    }
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& s : specs) {
      if (arg == s.name || (s.alias != nullptr && arg == s.alias)) spec = &s;
    }
    if (spec == nullptr) {
      *error = "unknown option '" + arg + "'";
      return false;
    }
    if (spec->takes_value && !inline_value) {
      if (i + 1 >= argc) {
        *error = std::string("option '") + spec->name + "' needs a value";
        return false;
      }
      value = argv[++i];
    } else if (!spec->takes_value && inline_value) {
      *error = std::string("option '") + spec->name + "' takes no value";
      return false;
    }
    out->values[spec->name] = value;
  }
  return true;
}

bool parse_uint64(const std::string& text, unsigned long long* value) {
  // Digits only: strtoull also takes leading spaces and a '+', and wraps "-1" around.
  if (text.empty() || text.size() > 20 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  // ERANGE: a value past 2^64 - 1 came back as ULLONG_MAX (a --seed that silently changed).
  if (errno == ERANGE || end != text.c_str() + text.size()) return false;
  *value = v;
  return true;
}

bool parse_float(const std::string& text, float* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const float v = std::strtof(text.c_str(), &end);
  // "nan", "inf" and values past float's range (ERANGE, returned as inf) are no numbers here;
  // underflow to a tiny value is kept (range checks of the callers decide).
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

}  // namespace t2mx::train_cli
