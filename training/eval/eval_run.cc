// `t2mx-train eval` (eval_run.h).
#include "training/eval/eval_run.h"

#include <chrono>
#include <cstdio>

#include <torch/torch.h>

#include "runtime/text/clip_vocabulary_file.h"
#include "training/eval/generate.h"
#include "training/train/caption_tokens.h"
#include "training/train/cpu_threads.h"

namespace t2mx::eval {
namespace {

const std::vector<float>& generated_rows(const GeneratedMotion& m, EvalPart part) {
  if (part == EvalPart::kHand) return m.hand;
  if (part == EvalPart::kFace) return m.face;
  return m.body;
}

std::string format(const char* fmt, double a, double b, double c) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, fmt, a, b, c);
  return buffer;
}

}  // namespace

Result<EvalRunReport> run_evaluation(const EvalRunOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  train::configure_cpu_threads(options.threads);
  T2MX_ASSIGN_OR_RETURN(data::PackedDataset dataset, data::PackedDataset::open(options.data));
  EvalRunReport report;
  Result<LabelClassifier> loaded = options.classifier.empty()
                                       ? LabelClassifier::train(dataset, options.classifier_options)
                                       : LabelClassifier::load(options.classifier);
  if (!loaded.ok()) return loaded.status().with_context("label classifier");
  LabelClassifier classifier = std::move(loaded).value();
  report.classifier_path = options.classifier;
  if (options.classifier.empty()) {
    report.classifier_path = options.run_dir + "/label_classifier.ckpt";
    T2MX_RETURN_IF_ERROR(classifier.save(report.classifier_path));
  }
  for (int p = 0; p < kNumEvalParts; ++p) {
    report.parts[p].real = classifier.evaluate(dataset, options.split, static_cast<EvalPart>(p));
  }

  const data::PackedHeader& header = dataset.header();
  const int dims[3] = {static_cast<int>(header.body_dim), static_cast<int>(header.hand_dim),
                       static_cast<int>(header.face_dim)};
  T2MX_ASSIGN_OR_RETURN(TrainedModels models, load_trained_models(options.run_dir, dims));
  Result<text::ClipTokenizer> tokenizer =
      text::load_clip_tokenizer(train::default_clip_merges_path());
  if (!tokenizer.ok()) return tokenizer.status().with_context("CLIP merges");

  std::vector<int> truth[kNumEvalParts], predicted[kNumEvalParts];
  for (std::size_t i = 0; i < dataset.num_samples(); ++i) {
    if (options.max_captions > 0 && report.captions >= options.max_captions) break;
    const data::PackedSampleView s = dataset.sample(i);
    if (s.split != options.split || s.texts.empty() || s.labels.empty() || s.body == nullptr) {
      continue;
    }
    GenerationOptions generation = options.generation;
    generation.seed = options.generation.seed + i;
    T2MX_ASSIGN_OR_RETURN(GeneratedMotion motion,
                          generate_motion(models, tokenizer.value(), s.texts[0], generation));
    ++report.captions;
    report.generated_frames += motion.num_frames;
    for (const data::PackedLabelView& l : s.labels) {
      const PartLabel label = part_label(l.track, l.label);
      const int p = static_cast<int>(label.part);
      const std::vector<float>& rows = generated_rows(motion, label.part);
      const int index = classifier.vocabulary(label.part).index_of(label.name);
      if (!classifier.has_part(label.part) || rows.empty() || index < 0) continue;
      const double scale = static_cast<double>(motion.num_frames) / std::max(1, s.num_frames);
      const int begin = static_cast<int>(l.begin_frame * scale);
      const int end = std::max(begin + 1, static_cast<int>(l.end_frame * scale));
      truth[p].push_back(index);
      predicted[p].push_back(classifier.predict(label.part, rows.data(), motion.num_frames, dims[p],
                                                label.column_offset, begin, end));
    }
  }
  for (int p = 0; p < kNumEvalParts; ++p) {
    report.parts[p].generated = score_predictions(
        truth[p], predicted[p],
        static_cast<int>(classifier.vocabulary(static_cast<EvalPart>(p)).names.size()));
  }
  report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

std::string report_table(const EvalRunReport& r) {
  std::string out = "part             real acc  (n)     generated acc  (n)    majority  uniform\n";
  for (int p = 0; p < kNumEvalParts; ++p) {
    const PartScores& s = r.parts[p];
    char line[160];
    std::snprintf(line, sizeof line, "%-16s %8.3f  (%-5d) %13.3f  (%-5d) %8.3f  %7.3f\n",
                  eval_part_name(static_cast<EvalPart>(p)), s.real.accuracy, s.real.count,
                  s.generated.accuracy, s.generated.count, s.generated.majority,
                  s.generated.uniform);
    out += line;
  }
  out += format("%.0f held-out captions, %.0f generated frames, %.1f s\n", r.captions,
                r.generated_frames, r.seconds);
  return out;
}

namespace {

std::string accuracy_json(const AccuracyReport& a) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "{\"count\": %d, \"correct\": %d, \"accuracy\": %.6f, \"majority_chance\": %.6f, "
                "\"uniform_chance\": %.6f, \"classes\": %d}",
                a.count, a.correct, a.accuracy, a.majority, a.uniform, a.num_classes);
  return buffer;
}

}  // namespace

std::string report_json(const EvalRunReport& r) {
  std::string out = "{\"parts\": {";
  for (int p = 0; p < kNumEvalParts; ++p) {
    if (p > 0) out += ", ";
    out += std::string("\"") + eval_part_name(static_cast<EvalPart>(p)) +
           "\": {\"real\": " + accuracy_json(r.parts[p].real) +
           ", \"generated\": " + accuracy_json(r.parts[p].generated) + "}";
  }
  char tail[256];
  std::snprintf(tail, sizeof tail,
                "}, \"captions\": %d, \"generated_frames\": %d, \"seconds\": %.3f, ", r.captions,
                r.generated_frames, r.seconds);
  out += tail;
  out += "\"classifier\": \"" + r.classifier_path + "\"}";
  return out;
}

}  // namespace t2mx::eval
