// `t2mx-train text ...`: see training/train/stage_runs.h (run_text).
#include <cstdio>

#include "training/cli/train_stage_arguments.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train text --data PACKED --out RUN_DIR [options]\n"
    "\n"
    "Trains the small text encoder (configs with text.trainable=1) contrastively against the\n"
    "frozen experts' motion features: the body's, and the hand's and face's where the config\n"
    "has their GPT branches (text.align_all_parts=1, the default; 0: the body alone). Needs\n"
    "RUN_DIR/vq_<part>.ckpt of each of those parts.\n"
    "\n"
    "  --clip PATH          TorchScript CLIP text weights (frozen-text configs such as paper)\n";

}  // namespace

int run_train_text(int argc, char** argv) {
  Arguments args;
  train::StageRunOptions options;
  const int usage = handle_usage("text", kUsage, argc, argv,
                                 train_option_specs({{"--clip", nullptr, true}}), &args, &options);
  if (usage >= 0) return usage;
  const Status status = train::run_text(options);
  if (!status.is_ok()) {
    std::fprintf(stderr, "t2mx-train text: %s\n", status.message());
    return 1;
  }
  return 0;
}

}  // namespace t2mx::train_cli
