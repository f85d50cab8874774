// A small command-line reader for the t2mx-train subcommands: options "--name value",
// "--name=value", "-o value", flags "--name", and positional arguments, in any order. A
// subcommand lists what it accepts; anything else is a usage error (exit status 2).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace t2mx::train_cli {

struct OptionSpec {
  const char* name;   // "--format"
  const char* alias;  // "-o" or nullptr
  bool takes_value;
};

struct Arguments {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;  // by spec name; flags map to ""
  bool has(const std::string& name) const { return values.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const;
};

// Parses argv[1..argc) (argv[0] is the subcommand's name). Returns false and writes the reason
// to `error` on an unknown option or a missing value.
bool parse_arguments(int argc, char** argv, const std::vector<OptionSpec>& specs, Arguments* out,
                     std::string* error);

// "a,b,,c" -> {"a", "b", "", "c"}: every item between commas, empty ones kept (so a caller can
// refuse "a,,b" or a trailing comma naming the option); "" is one empty item.
std::vector<std::string> split_comma_list(const std::string& list);

// Parses an unsigned integer (decimal digits only, at most 2^64 - 1: an overflowing --seed is
// refused, not clamped) / a finite float ("nan", "inf" and overflowing values are refused);
// false when `text` is not one, leaving `value` as it was.
bool parse_uint64(const std::string& text, unsigned long long* value);
bool parse_float(const std::string& text, float* value);

}  // namespace t2mx::train_cli
