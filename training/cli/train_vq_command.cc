// `t2mx-train vq --modality body|hand|face ...`: trains one VQ-VAE expert (training/train/
// vq_stage.h) into RUN_DIR/vq_<modality>.ckpt.
#include <cstdio>
#include <string>

#include "training/cli/train_stage_arguments.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train vq --modality body|hand|face --data PACKED --out RUN_DIR [options]\n"
    "\n"
    "Trains the VQ-VAE expert of one modality (paper section 3.1, eq. 2-3) on random crops of\n"
    "the high-quality train samples that carry it (face-only sources train the face expert).\n"
    "\n"
    "  --modality M         body, hand or face (required)\n";

}  // namespace

int run_train_vq(int argc, char** argv) {
  Arguments args;
  train::StageRunOptions options;
  const int usage =
      handle_usage("vq", kUsage, argc, argv, train_option_specs({{"--modality", nullptr, true}}),
                   &args, &options);
  if (usage >= 0) return usage;
  const std::string modality = args.get("--modality");
  models::Modality which;
  if (modality == "body") {
    which = models::Modality::kBody;
  } else if (modality == "hand") {
    which = models::Modality::kHand;
  } else if (modality == "face") {
    which = models::Modality::kFace;
  } else {
    std::fprintf(stderr, "t2mx-train vq: --modality '%s' is not body, hand or face\n\n%s%s",
                 modality.c_str(), kUsage, kTrainOptionsHelp);
    return 2;
  }
  const Status status = train::run_vq(options, which);
  if (!status.is_ok()) {
    std::fprintf(stderr, "t2mx-train vq: %s\n", status.message());
    return 1;
  }
  return 0;
}

}  // namespace t2mx::train_cli
