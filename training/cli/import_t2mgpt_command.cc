// `t2mx-train import-t2mgpt --vq FILE --gpt FILE [--mean F --std F] -o DIR`: T2M-GPT's released
// checkpoints, read as PyTorch wrote them, written out as our body-expert and GPT checkpoints
// (training/import_t2mgpt/t2mgpt_import.h).
#include <cstdio>
#include <string>

#include "training/cli/arguments.h"
#include "training/import_t2mgpt/t2mgpt_import.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train import-t2mgpt --vq VQ.pth --gpt GPT.pth [--mean Mean.npy --std Std.npy]\n"
    "                                -o DIR [options]\n"
    "\n"
    "Reads T2M-GPT's released files as PyTorch saved them (zip-format torch.save of\n"
    "{'net': state_dict} for the VQ-VAE, {'trans': state_dict} for the GPT) into the body\n"
    "expert and a single-branch GPT of the humanml3d config, dimensions read from the shapes,\n"
    "and writes DIR/vq_body.ckpt, DIR/gpt.ckpt and, with --mean/--std, DIR/body_mean.npy and\n"
    "DIR/body_std.npy. Without the statistics the imported models cannot be decoded to motion.\n"
    "\n"
    "  --vq FILE            VQ-VAE checkpoint (e.g. net_last.pth)\n"
    "  --gpt FILE           GPT checkpoint (e.g. net_best_fid.pth)\n"
    "  --mean FILE          T2M-GPT's Mean.npy (263 values)\n"
    "  --std FILE           T2M-GPT's Std.npy (263 values)\n"
    "  -o, --output DIR     folder to write (created if missing)\n"
    "  --heads N            GPT attention heads, not recorded in the weights (default 16)\n"
    "  --dilation-growth N  VQ residual dilation growth, not recorded (default 3)\n"
    "  -h, --help           this help\n"
    "\n"
    "Exit status: 0 written, 1 unreadable or mismatched file (the key is named), 2 usage error.\n";

bool parse_positive(const Arguments& args, const char* name, int fallback, int* out) {
  unsigned long long value = static_cast<unsigned long long>(fallback);
  if (args.has(name) && (!parse_uint64(args.get(name), &value) || value == 0 || value > 4096)) {
    std::fprintf(stderr, "t2mx-train import-t2mgpt: %s wants a positive integer, got '%s'\n\n%s",
                 name, args.get(name).c_str(), kUsage);
    return false;
  }
  *out = static_cast<int>(value);
  return true;
}

}  // namespace

int run_import_t2mgpt(int argc, char** argv) {
  Arguments args;
  std::string error;
  const std::vector<OptionSpec> specs = {{"--vq", nullptr, true},
                                         {"--gpt", nullptr, true},
                                         {"--mean", nullptr, true},
                                         {"--std", nullptr, true},
                                         {"--output", "-o", true},
                                         {"--heads", nullptr, true},
                                         {"--dilation-growth", nullptr, true},
                                         {"--help", "-h", false}};
  if (!parse_arguments(argc, argv, specs, &args, &error)) {
    std::fprintf(stderr, "t2mx-train import-t2mgpt: %s\n\n%s", error.c_str(), kUsage);
    return 2;
  }
  if (args.has("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!args.positional.empty() || !args.has("--vq") || !args.has("--gpt") ||
      !args.has("--output")) {
    std::fprintf(stderr, "t2mx-train import-t2mgpt: need --vq, --gpt and -o DIR\n\n%s", kUsage);
    return 2;
  }
  if (args.has("--mean") != args.has("--std")) {
    std::fprintf(stderr, "t2mx-train import-t2mgpt: --mean and --std go together\n\n%s", kUsage);
    return 2;
  }
  import_t2mgpt::T2mGptImportRequest request;
  request.vq_path = args.get("--vq");
  request.gpt_path = args.get("--gpt");
  request.mean_path = args.get("--mean");
  request.std_path = args.get("--std");
  request.out_dir = args.get("--output");
  if (!parse_positive(args, "--heads", request.hints.gpt_heads, &request.hints.gpt_heads) ||
      !parse_positive(args, "--dilation-growth", request.hints.vq_dilation_growth,
                      &request.hints.vq_dilation_growth)) {
    return 2;
  }
  Result<import_t2mgpt::T2mGptImportResult> result = import_t2mgpt::import_t2mgpt(request);
  if (!result.ok()) {
    std::fprintf(stderr, "t2mx-train import-t2mgpt: %s\n", result.status().message());
    return 1;
  }
  for (const std::string& warning : result.value().warnings) {
    std::fprintf(stderr, "t2mx-train import-t2mgpt: warning: %s\n", warning.c_str());
  }
  const models::ModelConfig& c = result.value().config;
  std::printf("VQ-VAE: input %d, width %d, codebook %d x %d, down_t %d, depth %d (%lld values)\n",
              c.body.input_dim, c.body.width, c.body.codebook_size, c.body.code_dim, c.body.down_t,
              c.body.depth, static_cast<long long>(result.value().vq_values));
  std::printf("GPT: embed %d, heads %d, layers %d + %d, block %d, condition %d (%lld values)\n",
              c.gpt.embed_dim, c.gpt.heads, c.gpt.base_layers, c.gpt.branch_layers,
              c.gpt.block_size, c.gpt.condition_dim,
              static_cast<long long>(result.value().gpt_values));
  for (const std::string& path : result.value().written) std::printf("wrote %s\n", path.c_str());
  return 0;
}

}  // namespace t2mx::train_cli
