// `t2mx-train gpt ...`: see training/train/stage_runs.h (run_gpt).
#include <cstdio>

#include "training/cli/train_stage_arguments.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train gpt --data PACKED --out RUN_DIR [options]\n"
    "\n"
    "Trains the multi-indexing GPT (paper section 3.2-3.3, eq. 4-7) on the dataset tokenised\n"
    "by the frozen experts of RUN_DIR (vq_body/vq_hand/vq_face.ckpt) and the text encoder of\n"
    "RUN_DIR/text.ckpt (or --clip).\n"
    "\n"
    "  --clip PATH          TorchScript CLIP text weights (frozen-text configs such as paper)\n"
    "  --experts-from RUN   reuse RUN's experts and text encoder (copied into RUN_DIR) and keep\n"
    "                       the encoder frozen: ablation runs then differ in the GPT alone\n";

}  // namespace

int run_train_gpt(int argc, char** argv) {
  Arguments args;
  train::StageRunOptions options;
  const int usage = handle_usage(
      "gpt", kUsage, argc, argv,
      train_option_specs({{"--clip", nullptr, true}, {"--experts-from", nullptr, true}}), &args,
      &options);
  if (usage >= 0) return usage;
  options.experts_from = args.get("--experts-from");
  const Status status = train::run_gpt(options);
  if (!status.is_ok()) {
    std::fprintf(stderr, "t2mx-train gpt: %s\n", status.message());
    return 1;
  }
  return 0;
}

}  // namespace t2mx::train_cli
