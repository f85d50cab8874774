// `t2mx-train eval --run RUN_DIR --data PACKED [--repeats N] [--json] ...`: the quality
// benchmark of a run (training/eval/eval_run.h).
#include <cstdio>
#include <memory>
#include <string>

#include "training/cli/arguments.h"
#include "training/cli/progress_bar.h"
#include "training/eval/eval_run.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train eval --run RUN_DIR --data PACKED [--repeats N] [--rows LIST] [--pairs]\n"
    "                       [--json] [options]\n"
    "\n"
    "The benchmark of Guo et al. and T2M-X on PACKED's held-out split: for every held-out\n"
    "whole-body caption, rows of motions (real: its own motion; vq: that motion through the\n"
    "run's experts, the ceiling; retrieval: the motion of the most similar train caption, the\n"
    "memorisation baseline; generated: the run's GPT; runtime: the run's .t2mx on the device\n"
    "runtime) are scored by R-precision top-1/2/3, MM-Dist, FID, Diversity and\n"
    "MultiModality in the embedding of a text-motion extractor\n"
    "trained on the train split, and by a per-part label classifier's balanced accuracy\n"
    "(body action with its side, hand gesture per hand, face expression), for all captions and\n"
    "for those showing a label combination the train split never has. Every figure is the mean\n"
    "+- 1.96 sd / sqrt(N) over N repetitions. Prints markdown tables.\n"
    "\n"
    "  --run RUN_DIR         trained run: gpt.ckpt and vq_<part>.ckpt\n"
    "  --data PACKED         packed dataset with labels (t2mx-train data synth)\n"
    "  --rows LIST           rows to score, comma-separated (default real,vq,retrieval,generated,\n"
    "                        and runtime with --runtime-model)\n"
    "  --runtime-model FILE  the run converted by t2mx-convert model: the runtime row scores the\n"
    "                        device runtime's frames of it, encoded as the data was\n"
    "  --repeats N           repetitions (default 20); generated motions are re-sampled in each\n"
    "  --max-captions N      score at most N held-out captions (default all; >= 32)\n"
    "  --mm-captions N       MultiModality over the first N captions (default 32; 0: skip)\n"
    "  --mm-generations N    motions per caption for MultiModality (default 30)\n"
    "  --pairs               also pair matching (body-hand, body-face, hand-face extractors)\n"
    "  --extractors DIR      where the extractors are kept (default: PACKED's folder); each\n"
    "                        missing one is trained on PACKED and saved as DIR/<kind>.extractor\n"
    "  --extractor-steps N   optimizer steps when training one (default 1500)\n"
    "  --classifier CKPT     label classifier to use (default: train one and save it as\n"
    "                        RUN_DIR/label_classifier.ckpt)\n"
    "  --classifier-steps N  optimizer steps per part when training it (default 800)\n"
    "  --seed S              sampling seed (default 0)\n"
    "  --greedy              argmax tokens\n"
    "  --temperature T       softmax temperature (default 1; 0 = greedy)\n"
    "  --top-k K             sample among the K most likely tokens (default 0 = all)\n"
    "  --threads N           LibTorch threads (default: LibTorch's choice)\n"
    "  --json                print the report as JSON on stdout\n"
    "  -h, --help            this help\n"
    "\n"
    "Exit status: 0 evaluated, 1 failure, 2 usage error.\n";

int usage_error(const std::string& message) {
  std::fprintf(stderr, "t2mx-train eval: %s\n\n%s", message.c_str(), kUsage);
  return 2;
}

}  // namespace

int run_eval(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {{"--run", nullptr, true},
                                         {"--data", nullptr, true},
                                         {"--classifier", nullptr, true},
                                         {"--classifier-steps", nullptr, true},
                                         {"--max-captions", nullptr, true},
                                         {"--seed", nullptr, true},
                                         {"--greedy", nullptr, false},
                                         {"--temperature", nullptr, true},
                                         {"--top-k", nullptr, true},
                                         {"--threads", nullptr, true},
                                         {"--json", nullptr, false},
                                         {"--help", "-h", false},
                                         {"--rows", nullptr, true},
                                         {"--repeats", nullptr, true},
                                         {"--mm-captions", nullptr, true},
                                         {"--mm-generations", nullptr, true},
                                         {"--pairs", nullptr, false},
                                         {"--extractors", nullptr, true},
                                         {"--extractor-steps", nullptr, true},
                                         {"--runtime-model", nullptr, true}};
  Arguments args;
  std::string error;
  if (!parse_arguments(argc, argv, specs, &args, &error)) return usage_error(error);
  if (args.has("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  eval::EvalRunOptions options;
  options.run_dir = args.get("--run");
  options.data = args.get("--data");
  options.classifier = args.get("--classifier");
  if (options.run_dir.empty()) return usage_error("--run RUN_DIR is required");
  if (options.data.empty()) return usage_error("--data PACKED is required");
  unsigned long long number = 0;
  auto read_uint = [&](const char* name, unsigned long long* value) {
    if (!args.has(name)) return true;
    return parse_uint64(args.get(name), value);
  };
  number = static_cast<unsigned long long>(options.classifier_options.steps);
  if (!read_uint("--classifier-steps", &number) || number == 0)
    return usage_error("--classifier-steps must be a positive integer");
  options.classifier_options.steps = static_cast<int>(number);
  number = 0;
  if (!read_uint("--max-captions", &number))
    return usage_error("--max-captions must be an integer");
  options.max_captions = static_cast<int>(number);
  number = 0;
  if (!read_uint("--seed", &number)) return usage_error("--seed must be an integer");
  options.generation.seed = number;
  number = 0;
  if (!read_uint("--top-k", &number)) return usage_error("--top-k must be an integer");
  options.generation.sampling.top_k = static_cast<int>(number);
  options.generation.sampling.greedy = args.has("--greedy");
  if (args.has("--temperature") &&
      (!parse_float(args.get("--temperature"), &options.generation.sampling.temperature) ||
       options.generation.sampling.temperature < 0.0f)) {
    return usage_error("--temperature must be a number >= 0");
  }
  // The device's sampler decides what is valid (NaN, top-k overflow, ...).
  const Status sampling = gpt::validate_sampling_options(options.generation.sampling);
  if (!sampling.is_ok()) return usage_error(sampling.message());
  number = 0;
  if (!read_uint("--threads", &number)) return usage_error("--threads must be an integer");
  options.threads = static_cast<int>(number);

  const struct {
    const char* name;
    int* value;
    unsigned long long least;
  } counts[] = {{"--repeats", &options.repeats, 1},
                {"--mm-captions", &options.mm_captions, 0},
                {"--mm-generations", &options.mm_generations, 2},
                {"--extractor-steps", &options.extractor_options.steps, 1}};
  for (const auto& c : counts) {
    number = static_cast<unsigned long long>(*c.value);
    if (!read_uint(c.name, &number) || number < c.least || number > 1000000) {
      return usage_error(std::string(c.name) + " must be an integer >= " + std::to_string(c.least));
    }
    *c.value = static_cast<int>(number);
  }
  if (options.max_captions > 0 && options.max_captions < 32)
    return usage_error("--max-captions must be 0 (all) or at least 32 (one R-precision batch)");
  options.runtime_model = args.get("--runtime-model");
  if (args.has("--runtime-model") && options.runtime_model.empty())
    return usage_error("--runtime-model needs a .t2mx file");
  if (!options.runtime_model.empty()) options.rows.push_back("runtime");
  if (args.has("--rows")) {
    options.rows.clear();
    for (const std::string& row : split_comma_list(args.get("--rows"))) {
      if (!eval::is_quality_row(row))
        return usage_error("--rows takes real, vq, retrieval, generated and runtime, got '" + row +
                           "'");
      options.rows.push_back(row);
    }
  }
  options.pairs = args.has("--pairs");
  options.extractors = args.get("--extractors");

  std::string stage;
  const bool show = ProgressBar::stderr_is_terminal();
  std::unique_ptr<ProgressBar> holder;
  options.progress = [&](const std::string& what, int done, int total) {
    if (what != stage) {
      if (holder) holder->finish();
      stage = what;
      if (show) std::fprintf(stderr, "%s\n", stage.c_str());
      holder = std::make_unique<ProgressBar>(stage.c_str(), show);
    }
    holder->update(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
  };
  Result<eval::EvalRunReport> report = eval::run_evaluation(options);
  if (holder) holder->finish();
  if (!report.ok()) {
    std::fprintf(stderr, "t2mx-train eval: %s\n", report.status().message());
    return 1;
  }
  if (args.has("--json")) {
    std::printf("%s\n", eval::report_json(report.value()).c_str());
  } else {
    std::fputs(eval::report_table(report.value()).c_str(), stdout);
  }
  return 0;
}

}  // namespace t2mx::train_cli
