// Subcommand tables for the command-line programs (t2mx, t2mx-convert): each program's main
// is a table of {name, one-line help, run function}, one source file per subcommand, so adding
// a subcommand is one new file and one table line.
#pragma once

#include <cstddef>

namespace t2mx::cli {

// `run` gets argv with the subcommand name at argv[0]; returns the exit status
// (0 success, 1 failure, 2 usage error).
struct Subcommand {
  const char* name;
  const char* help;
  int (*run)(int argc, char** argv);
};

// Runs the subcommand named by argv[1]. `--help`/`-h`/no argument prints the table (exit 0 for
// --help, 2 without an argument); `--version` prints the t2mx version; an unknown name is a
// usage error (2). Usage and errors go to stderr, help to stdout.
int run_subcommands(const char* program, const char* summary, const Subcommand* table,
                    std::size_t count, int argc, char** argv);

}  // namespace t2mx::cli
