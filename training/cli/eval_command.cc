// `t2mx-train eval --run RUN_DIR --data PACKED [--classifier CKPT] [--json] ...`: scores a run's
// generated motions per part with the label classifier (training/eval/eval_run.h).
#include <cstdio>
#include <string>

#include "training/cli/arguments.h"
#include "training/eval/eval_run.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train eval --run RUN_DIR --data PACKED [--classifier CKPT] [--json] [options]\n"
    "\n"
    "Checks that generated motion follows its text: a small per-part classifier trained on the\n"
    "benchmark's ground-truth labels (body action, hand gesture, face expression) scores the\n"
    "motion generated for every held-out caption against that caption's labels. Prints, per\n"
    "part, the classifier's accuracy on held-out real motion (its own validity check), its\n"
    "accuracy on generated motion, and chance (majority class, uniform).\n"
    "\n"
    "  --run RUN_DIR         trained run: gpt.ckpt and vq_<part>.ckpt\n"
    "  --data PACKED         packed dataset with labels (t2mx-train data synth)\n"
    "  --classifier CKPT     label classifier to use (default: train one and save it as\n"
    "                        RUN_DIR/label_classifier.ckpt)\n"
    "  --classifier-steps N  optimizer steps per part when training it (default 800)\n"
    "  --max-captions N      score at most N held-out captions (default all)\n"
    "  --seed S              sampling seed (default 0; caption i uses S + i)\n"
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
  const std::vector<OptionSpec> specs = {
      {"--run", nullptr, true},          {"--data", nullptr, true},
      {"--classifier", nullptr, true},   {"--classifier-steps", nullptr, true},
      {"--max-captions", nullptr, true}, {"--seed", nullptr, true},
      {"--greedy", nullptr, false},      {"--temperature", nullptr, true},
      {"--top-k", nullptr, true},        {"--threads", nullptr, true},
      {"--json", nullptr, false},        {"--help", "-h", false}};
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

  Result<eval::EvalRunReport> report = eval::run_evaluation(options);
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
