// Subcommand dispatch and the shared usage text.
#include "tools/cli/subcommand.h"

#include <cstdio>
#include <cstring>

#include "runtime/model/model_version.h"

namespace t2mx::cli {
namespace {

void print_usage(std::FILE* out, const char* program, const char* summary, const Subcommand* table,
                 std::size_t count) {
  std::fprintf(out, "%s: %s\n\nusage: %s <command> [options]   (%s <command> --help)\n\n", program,
               summary, program, program);
  // The names' column as wide as the longest name (import-t2mgpt), at least 12.
  int width = 12;
  for (std::size_t i = 0; i < count; ++i) {
    const int length = static_cast<int>(std::strlen(table[i].name));
    if (length > width) width = length;
  }
  for (std::size_t i = 0; i < count; ++i)
    std::fprintf(out, "  %-*s %s\n", width, table[i].name, table[i].help);
}

}  // namespace

int run_subcommands(const char* program, const char* summary, const Subcommand* table,
                    std::size_t count, int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr, program, summary, table, count);
    return 2;
  }
  const char* name = argv[1];
  if (std::strcmp(name, "--help") == 0 || std::strcmp(name, "-h") == 0 ||
      std::strcmp(name, "help") == 0) {
    print_usage(stdout, program, summary, table, count);
    return 0;
  }
  if (std::strcmp(name, "--version") == 0) {
    std::printf("%s %s\n", program, model::t2mx_version_string());
    return 0;
  }
  for (std::size_t i = 0; i < count; ++i)
    if (std::strcmp(name, table[i].name) == 0) return table[i].run(argc - 1, argv + 1);
  std::fprintf(stderr, "%s: unknown command '%s'\n\n", program, name);
  print_usage(stderr, program, summary, table, count);
  return 2;
}

}  // namespace t2mx::cli
