// Runs a t2mx subcommand in-process (the tools' `int command(argc, argv, out, err)` entry
// points), as the export and generate tests do, also under QEMU: its exit status, and what it
// wrote to stdout and stderr.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace t2mx::tools::testing {

struct CommandRun {
  int exit_code = -1;
  std::string out, err;
};

// Everything in `f` from its start; closes it.
inline std::string read_and_close(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
  std::fclose(f);
  return text;
}

using InProcessCommand = int (*)(int argc, char** argv, std::FILE* out, std::FILE* err);

// `command` with argv = {name, args...}.
inline CommandRun run_in_process(InProcessCommand command, const char* name,
                                 std::vector<std::string> args) {
  args.insert(args.begin(), name);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  CommandRun r;
  r.exit_code = command(static_cast<int>(argv.size()), argv.data(), out, err);
  r.out = read_and_close(out);
  r.err = read_and_close(err);
  return r;
}

}  // namespace t2mx::tools::testing
