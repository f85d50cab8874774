// Shared options of the training subcommands (see train_stage_arguments.h).
#include "training/cli/train_stage_arguments.h"

#include <cstdio>
#include <cstdlib>

namespace t2mx::train_cli {

const char* const kTrainOptionsHelp =
    "  --data PACKED        packed dataset (t2mx-train data import / data synth)\n"
    "  --config NAME|FILE   small (default), paper, humanml3d, or a key=value config file\n"
    "                       (its name= or base= picks the base the keys override)\n"
    "  --out RUN_DIR        run folder: <stage>.ckpt, <stage>_log.csv, <stage>_loss.png,\n"
    "                       <stage>_config.txt\n"
    "  --seed S             seed of weights, batches and crops (default 1)\n"
    "  --steps N            optimizer steps to reach (default: the config's optim.vq.steps,\n"
    "                       optim.text.steps or optim.gpt.steps; small: 2000, 600, 3500)\n"
    "  --device cpu|cuda    where to train (default cpu)\n"
    "  --resume             continue RUN_DIR's checkpoint (same seed, config, threads)\n"
    "  --threads N          LibTorch threads (default: LibTorch's choice); OpenBLAS gets 1\n"
    "                       while LibTorch runs more (the two pools fight otherwise)\n"
    "  --validate-every N   validation interval in steps (default steps / 10)\n"
    "  --checkpoint-every N checkpoint interval in steps (default steps / 10)\n"
    "  --quiet              no progress line\n"
    "  --optimizer NAME     adamw (default), or sgd: plain SGD at the stage's learning rate\n"
    "  -h, --help           this help\n"
    "\n"
    "Each stage has its own optimiser (optim.vq.*, optim.text.*, optim.gpt.*). The config\n"
    "and a batch that cannot fit in memory are refused before training starts.\n"
    "Progress goes to stderr (redrawn on a terminal, plain lines otherwise). SIGINT/SIGTERM\n"
    "writes a checkpoint and stops; --resume continues with identical losses.\n"
    "\n"
    "Data-parallel training (one process per rank; docs/data-parallel.md):\n"
    "  --world-size N       processes in the run (default 1, or $WORLD_SIZE)\n"
    "  --rank R             this process, 0..N-1 (default 0, or $RANK); rank 0 writes RUN_DIR\n"
    "  --master HOST:PORT   rank 0's address, where it listens (or $MASTER_ADDR:$MASTER_PORT)\n"
    "  --store-file PATH    instead of --master: a fresh file every rank sees (one machine or a\n"
    "                       shared filesystem)\n"
    "  --local-rank R       this process's index on its machine (or $LOCAL_RANK): with\n"
    "                       --device cuda it trains on GPU R (default: the rank), modulo the\n"
    "                       machine's GPUs\n"
    "  --interface IFACE    network interface for the ranks' traffic (or $GLOO_SOCKET_IFNAME)\n"
    "  --peer-timeout S     seconds to wait for another rank before stopping (default 300)\n"
    "\n"
    "Exit status: 0 trained, 1 failure, 2 usage error.\n";

std::vector<OptionSpec> train_option_specs(const std::vector<OptionSpec>& extra) {
  std::vector<OptionSpec> specs = {{"--data", nullptr, true},
                                   {"--config", nullptr, true},
                                   {"--out", nullptr, true},
                                   {"--seed", nullptr, true},
                                   {"--steps", nullptr, true},
                                   {"--device", nullptr, true},
                                   {"--resume", nullptr, false},
                                   {"--threads", nullptr, true},
                                   {"--validate-every", nullptr, true},
                                   {"--checkpoint-every", nullptr, true},
                                   {"--quiet", nullptr, false},
                                   {"--optimizer", nullptr, true},
                                   {"--world-size", nullptr, true},
                                   {"--rank", nullptr, true},
                                   {"--local-rank", nullptr, true},
                                   {"--master", nullptr, true},
                                   {"--store-file", nullptr, true},
                                   {"--interface", nullptr, true},
                                   {"--peer-timeout", nullptr, true},
                                   {"--help", "-h", false}};
  specs.insert(specs.end(), extra.begin(), extra.end());
  return specs;
}

namespace {

// The option's value, else the environment variable's (torchrun's names), else "".
std::string option_or_environment(const Arguments& args, const char* option, const char* variable) {
  if (args.has(option)) return args.get(option);
  const char* value = std::getenv(variable);
  return value != nullptr ? value : "";
}

bool read_parallel_options(const Arguments& args, train::ProcessGroupOptions* parallel,
                           std::string* error) {
  struct Count {
    const char* option;
    const char* variable;
    int* field;
  };
  const Count counts[] = {{"--world-size", "WORLD_SIZE", &parallel->world_size},
                          {"--rank", "RANK", &parallel->rank},
                          {"--local-rank", "LOCAL_RANK", &parallel->local_rank}};
  for (const auto& [option, variable, field] : counts) {
    const std::string text = option_or_environment(args, option, variable);
    if (text.empty()) continue;
    unsigned long long value = 0;
    if (!parse_uint64(text, &value) || value > 4096) {
      *error = std::string(option) + " '" + text + "' is not a rank count (from " +
               (args.has(option) ? "the command line" : std::string("$") + variable) + ")";
      return false;
    }
    *field = static_cast<int>(value);
  }
  parallel->master = args.get("--master");
  const char* address = std::getenv("MASTER_ADDR");
  const char* port = std::getenv("MASTER_PORT");
  if (parallel->master.empty() && !args.has("--store-file") && address != nullptr &&
      port != nullptr && parallel->world_size > 1) {
    parallel->master = std::string(address) + ":" + port;
  }
  parallel->store_file = args.get("--store-file");
  parallel->interface = option_or_environment(args, "--interface", "GLOO_SOCKET_IFNAME");
  if (args.has("--peer-timeout")) {
    unsigned long long value = 0;
    if (!parse_uint64(args.get("--peer-timeout"), &value) || value == 0 || value > 86400) {
      *error = "--peer-timeout '" + args.get("--peer-timeout") + "' is not 1..86400 seconds";
      return false;
    }
    parallel->timeout_seconds = static_cast<int>(value);
  }
  const Status valid = train::check_process_group_options(*parallel);
  if (!valid.is_ok()) {
    *error = valid.message();
    return false;
  }
  return true;
}

}  // namespace

bool read_train_options(const Arguments& args, train::StageRunOptions* options,
                        std::string* error) {
  options->data = args.get("--data");
  options->out = args.get("--out");
  options->config = args.get("--config", "small");
  options->device = args.get("--device", "cpu");
  options->resume = args.has("--resume");
  options->clip = args.get("--clip");
  if (args.has("--quiet")) options->progress = train::TrainingProgress::Mode::kQuiet;
  if (options->data.empty()) {
    *error = "--data PACKED is required";
    return false;
  }
  if (options->out.empty()) {
    *error = "--out RUN_DIR is required";
    return false;
  }
  unsigned long long value = 0;
  if (args.has("--seed")) {
    if (!parse_uint64(args.get("--seed"), &value)) {
      *error = "--seed '" + args.get("--seed") + "' is not an unsigned integer";
      return false;
    }
    options->seed = value;
  }
  const std::pair<const char*, std::int64_t*> counts[] = {
      {"--steps", &options->steps},
      {"--validate-every", &options->validate_every},
      {"--checkpoint-every", &options->checkpoint_every}};
  for (const auto& [name, target] : counts) {
    if (!args.has(name)) continue;
    if (!parse_uint64(args.get(name), &value) || value == 0) {
      *error = std::string(name) + " '" + args.get(name) + "' is not a positive integer";
      return false;
    }
    *target = static_cast<std::int64_t>(value);
  }
  if (args.has("--threads")) {
    if (!parse_uint64(args.get("--threads"), &value) || value == 0 || value > 1024) {
      *error = "--threads '" + args.get("--threads") + "' is not a thread count";
      return false;
    }
    options->threads = static_cast<int>(value);
  }
  if (options->device != "cpu" && options->device != "cuda") {
    *error = "--device '" + options->device + "' is not cpu or cuda";
    return false;
  }
  const std::string optimizer = args.get("--optimizer", "adamw");
  if (optimizer != "adamw" && optimizer != "sgd") {
    *error = "--optimizer '" + optimizer + "' is not adamw or sgd";
    return false;
  }
  options->optimizer =
      optimizer == "sgd" ? train::OptimizerKind::kSgd : train::OptimizerKind::kAdamW;
  return read_parallel_options(args, &options->parallel, error);
}

int handle_usage(const char* command, const char* usage, int argc, char** argv,
                 const std::vector<OptionSpec>& specs, Arguments* args,
                 train::StageRunOptions* options) {
  std::string error;
  if (!parse_arguments(argc, argv, specs, args, &error)) {
    std::fprintf(stderr, "t2mx-train %s: %s\n\n%s%s", command, error.c_str(), usage,
                 kTrainOptionsHelp);
    return 2;
  }
  if (args->has("--help")) {
    std::printf("%s%s", usage, kTrainOptionsHelp);
    return 0;
  }
  if (!args->positional.empty()) {
    std::fprintf(stderr, "t2mx-train %s: unexpected argument '%s'\n\n%s%s", command,
                 args->positional[0].c_str(), usage, kTrainOptionsHelp);
    return 2;
  }
  if (!read_train_options(*args, options, &error)) {
    std::fprintf(stderr, "t2mx-train %s: %s\n\n%s%s", command, error.c_str(), usage,
                 kTrainOptionsHelp);
    return 2;
  }
  return -1;
}

}  // namespace t2mx::train_cli
