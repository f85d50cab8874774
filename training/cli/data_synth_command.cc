// `t2mx-train data synth -o OUT --count N [--seed S] [--subset NAME,...]`: generates the
// synthetic partially annotated benchmark (training/data/synth) into a packed dataset file, with
// the full ground-truth labels beside it (OUT.labels.jsonl), and reports how fast it went.
#include <sys/stat.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "platform/clock.h"
#include "runtime/export/json_text.h"
#include "training/cli/arguments.h"
#include "training/cli/canonical_skeleton.h"
#include "training/cli/progress_bar.h"
#include "training/data/synth/synth_dataset_writer.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train data synth -o OUT --count N [--seed S] [--subset NAME[,NAME...]]\n"
    "                             [--split-by sequence|combination] [--held-out SHARE]\n"
    "                             [--threads T] [--rig PATH] [--clean] [--json]\n"
    "\n"
    "Generates procedural SMPL-X sequences (2-10 s, 30 fps) with captions and ground-truth\n"
    "labels (body actions, hand gestures, facial expressions, with their frames and intensity)\n"
    "into a packed dataset file; the labels also go to OUT.labels.jsonl. The output depends only\n"
    "on --seed, --count, --subset, --split-by, --clean and the rig, never on --threads.\n"
    "\n"
    "  -o, --output OUT  a .t2mxdata file, or a directory (then OUT/synth.t2mxdata)\n"
    "  --count N         number of sequences (>= 1)\n"
    "  --seed S          random seed (default 0)\n"
    "  --subset NAMES    body (HumanML3D-like, body only), face (BAUM-like), body_hand\n"
    "                    (Mixamo/GRAB-like), whole_body_lq (IDEA400-like: jitter, damped\n"
    "                    expressions, short captions), or mixed (default: all four in the\n"
    "                    proportions of the paper's Table 2); several separated by commas\n"
    "  --split-by RULE   sequence: 80/10/10 by each sequence's seed (default); combination:\n"
    "                    every sequence showing a held-out (action, gesture, expression)\n"
    "                    triple is test, so training never sees those triples; the rest\n"
    "                    train/val 8:1\n"
    "  --held-out SHARE  with --split-by combination: share of triples held out (default\n"
    "                    0.02, about 10 % of sequences)\n"
    "  --threads T       worker threads (default: the number of cores)\n"
    "  --rig PATH        .t2mxrig whose rest skeleton the motion is posed on (default: the\n"
    "                    stand-in rig)\n"
    "  --clean           leave the lower-quality subset undegraded (its clean twins)\n"
    "  --json            print the summary as JSON on stdout\n"
    "  -h, --help        this help\n"
    "\n"
    "Exit status: 0 written, 1 failed (I/O, rig), 2 usage error.\n";

bool is_directory(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

bool parse_subsets(const std::string& text, std::vector<synth::SynthSubset>* subsets) {
  std::stringstream list(text);
  std::string name;
  while (std::getline(list, name, ',')) {
    if (name == "mixed") {
      subsets->clear();
      return true;
    }
    synth::SynthSubset subset;
    if (!synth::parse_subset(name, &subset)) return false;
    subsets->push_back(subset);
  }
  return !subsets->empty();
}

}  // namespace

int run_data_synth(int argc, char** argv) {
  Arguments args;
  std::string error;
  const std::vector<OptionSpec> specs = {
      {"--output", "-o", true},      {"--count", nullptr, true},   {"--seed", nullptr, true},
      {"--subset", nullptr, true},   {"--threads", nullptr, true}, {"--rig", nullptr, true},
      {"--clean", nullptr, false},   {"--json", nullptr, false},   {"--help", "-h", false},
      {"--split-by", nullptr, true}, {"--held-out", nullptr, true}};
  if (!parse_arguments(argc, argv, specs, &args, &error)) {
    std::fprintf(stderr, "t2mx-train data synth: %s\n\n%s", error.c_str(), kUsage);
    return 2;
  }
  if (args.has("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  unsigned long long count = 0, seed = 0, threads = std::thread::hardware_concurrency();
  if (threads == 0) threads = 2;
  if (!args.positional.empty() || !args.has("--output") || !args.has("--count") ||
      !parse_uint64(args.get("--count"), &count) || count == 0 || count > 100000000ull) {
    std::fprintf(stderr, "t2mx-train data synth: need -o OUT and --count N (1..1e8)\n\n%s", kUsage);
    return 2;
  }
  if ((args.has("--seed") && !parse_uint64(args.get("--seed"), &seed)) ||
      (args.has("--threads") &&
       (!parse_uint64(args.get("--threads"), &threads) || threads == 0 || threads > 256))) {
    std::fprintf(stderr, "t2mx-train data synth: --seed and --threads (1..256) take integers\n");
    return 2;
  }
  synth::SynthOptions options;
  options.seed = seed;
  options.degrade = !args.has("--clean");
  if (args.has("--subset") && !parse_subsets(args.get("--subset"), &options.subsets)) {
    std::fprintf(stderr,
                 "t2mx-train data synth: --subset takes body, face, body_hand, whole_body_lq or "
                 "mixed, got '%s'\n",
                 args.get("--subset").c_str());
    return 2;
  }
  const std::string split_by = args.get("--split-by", "sequence");
  if (split_by != "sequence" && split_by != "combination") {
    std::fprintf(stderr,
                 "t2mx-train data synth: --split-by takes sequence or combination, got '%s'\n",
                 split_by.c_str());
    return 2;
  }
  if (split_by == "combination") options.split_rule = synth::SplitRule::kLabelCombination;
  if (args.has("--held-out")) {
    float share = 0.0f;
    if (split_by != "combination" || !parse_float(args.get("--held-out"), &share) ||
        !(share > 0.0f && share < 1.0f)) {
      std::fprintf(stderr,
                   "t2mx-train data synth: --held-out takes a share in (0, 1) and needs "
                   "--split-by combination\n");
      return 2;
    }
    options.held_out_share = share;
  }
  Result<motion::Skeleton> canonical =
      load_canonical_skeleton(args.get("--rig", default_rig_path()));
  if (!canonical.ok()) {
    std::fprintf(stderr, "t2mx-train data synth: %s\n", canonical.status().message());
    return 1;
  }
  options.skeleton = canonical.value();

  synth::SynthWriteOptions write;
  write.path = args.get("--output");
  if (is_directory(write.path)) write.path += "/synth.t2mxdata";
  write.count = static_cast<int>(count);
  write.threads = static_cast<int>(threads);
  ProgressBar bar("sequences", ProgressBar::stderr_is_terminal());
  write.progress = [&bar](int done, int total) {
    bar.update(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
  };
  const std::int64_t start = platform::monotonic_ns();
  const Status status = synth::write_synth_dataset(options, write);
  const double seconds = (platform::monotonic_ns() - start) * 1e-9;
  bar.finish();
  if (!status.is_ok()) {
    std::fprintf(stderr, "t2mx-train data synth: %s\n", status.message());
    return 1;
  }
  const double rate = seconds > 0.0 ? count / seconds : 0.0;
  if (args.has("--json")) {
    // Paths through json_string: a file name with a quote or invalid UTF-8 stays valid JSON.
    using exporter::json_number;
    using exporter::json_string;
    std::printf(
        "{\"output\": %s, \"labels\": %s, \"sequences\": %llu, \"seed\": %llu, "
        "\"threads\": %llu, \"seconds\": %s, \"sequences_per_second\": %s}\n",
        json_string(write.path).c_str(), json_string(write.path + ".labels.jsonl").c_str(), count,
        seed, threads, json_number(seconds, 4).c_str(), json_number(rate, 4).c_str());
  } else {
    std::printf(
        "wrote %llu sequences to %s (labels: %s.labels.jsonl) in %.2f s: %.1f sequences/s "
        "on %llu threads\n",
        count, write.path.c_str(), write.path.c_str(), seconds, rate, threads);
  }
  return 0;
}

}  // namespace t2mx::train_cli
