// `t2mx-train all ...`: see training/train/stage_runs.h (run_all).
#include <cstdio>

#include "training/cli/train_stage_arguments.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train all --data PACKED --out RUN_DIR [options]\n"
    "\n"
    "Runs every stage in order: vq body, hand, face, text, gpt, each to --steps (or the\n"
    "config's steps for it). With --resume, finished stages are kept and the others continue.\n"
    "The small config takes about 30 minutes on 2 CPU cores (README: the measured run).\n"
    "\n"
    "  --clip PATH          TorchScript CLIP text weights (frozen-text configs such as paper)\n";

}  // namespace

int run_train_all(int argc, char** argv) {
  Arguments args;
  train::StageRunOptions options;
  const int usage = handle_usage("all", kUsage, argc, argv,
                                 train_option_specs({{"--clip", nullptr, true}}), &args, &options);
  if (usage >= 0) return usage;
  const Status status = train::run_all(options);
  if (!status.is_ok()) {
    std::fprintf(stderr, "t2mx-train all: %s\n", status.message());
    return 1;
  }
  return 0;
}

}  // namespace t2mx::train_cli
