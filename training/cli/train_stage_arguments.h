// The options every training subcommand of t2mx-train shares (vq, text, gpt, all), parsed into
// train::StageRunOptions, and their help text.
#pragma once

#include <string>
#include <vector>

#include "training/cli/arguments.h"
#include "training/train/stage_runs.h"

namespace t2mx::train_cli {

// Lines of help for the shared options (what each --help prints after its own text).
extern const char* const kTrainOptionsHelp;

// The shared option specs, plus `extra` ones of a subcommand.
std::vector<OptionSpec> train_option_specs(const std::vector<OptionSpec>& extra = {});

// Parses and checks the shared options; false with the reason in `error` on a bad value or a
// missing --data / --out.
bool read_train_options(const Arguments& args, train::StageRunOptions* options, std::string* error);

// Runs `parse`d arguments through the usual exit-status rules: prints `usage` for --help (0),
// the error and usage for a usage error (2). Returns -1 when the command should go on.
int handle_usage(const char* command, const char* usage, int argc, char** argv,
                 const std::vector<OptionSpec>& specs, Arguments* args,
                 train::StageRunOptions* options);

}  // namespace t2mx::train_cli
