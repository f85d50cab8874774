// `t2mx-train`: the host training tool. One entry per subcommand; each lives in its own file
// (`int run_<name>(int argc, char** argv)` in t2mx::train_cli), declared below and listed in
// kSubcommands.
#include <iterator>

#include "tools/cli/subcommand.h"

namespace t2mx::train_cli {
int run_data(int argc, char** argv);
int run_train_vq(int argc, char** argv);
int run_train_text(int argc, char** argv);
int run_train_gpt(int argc, char** argv);
int run_train_all(int argc, char** argv);
int run_eval(int argc, char** argv);
int run_eval_report(int argc, char** argv);
int run_import_t2mgpt(int argc, char** argv);
}  // namespace t2mx::train_cli

namespace {

const t2mx::cli::Subcommand kSubcommands[] = {
    {"data",
     "import, inspect, generate and export training data (import, stats, jitter, synth, "
     "export)",
     t2mx::train_cli::run_data},
    {"vq", "train one VQ-VAE expert (--modality body|hand|face)", t2mx::train_cli::run_train_vq},
    {"text", "train the small text encoder against motion features",
     t2mx::train_cli::run_train_text},
    {"gpt", "train the multi-indexing GPT on the frozen experts' tokens",
     t2mx::train_cli::run_train_gpt},
    {"all", "run every training stage in order (vq body/hand/face, text, gpt)",
     t2mx::train_cli::run_train_all},
    {"eval", "the quality benchmark: R-precision, FID, ... and per-part balanced accuracy",
     t2mx::train_cli::run_eval},
    {"eval-report",
     "several runs' eval --json reports as one table, over seeds, with the ordering and a figure",
     t2mx::train_cli::run_eval_report},
    {"import-t2mgpt", "T2M-GPT's released VQ-VAE and GPT checkpoints -> our checkpoints",
     t2mx::train_cli::run_import_t2mgpt},
};

}  // namespace

int main(int argc, char** argv) {
  return t2mx::cli::run_subcommands("t2mx-train", "train T2M-X models on the host", kSubcommands,
                                    std::size(kSubcommands), argc, argv);
}
