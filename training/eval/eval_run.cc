// `t2mx-train eval` (eval_run.h).
#include "training/eval/eval_run.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>

#include <torch/torch.h>

#include "runtime/motion/feature_layout.h"
#include "runtime/text/clip_vocabulary_file.h"
#include "training/data/preprocess/label_combinations.h"
#include "training/eval/caption_words.h"
#include "training/eval/generate.h"
#include "training/eval/runtime_generation.h"
#include "training/train/caption_tokens.h"
#include "training/train/cpu_threads.h"
#include "training/train/frozen_expert.h"

namespace t2mx::eval {
namespace {

constexpr int kBatch = 32;  // Guo's R-precision batch
constexpr int kDiversityPairs = 300;
constexpr int kMultimodalityPairs = 10;
// Captions generated together by the LibTorch models (generate_motions).
constexpr std::size_t kGenerationBatch = 32;

// A motion a row owns (vq, generated); rows[p] empty where the part is not made.
struct OwnedMotion {
  int num_frames = 0;
  std::vector<float> rows[3];
  MotionRows view() const {
    MotionRows m;
    m.num_frames = num_frames;
    for (int p = 0; p < 3; ++p) m.rows[p] = rows[p].empty() ? nullptr : rows[p].data();
    return m;
  }
};

OwnedMotion owned(GeneratedMotion&& g) {
  OwnedMotion m;
  m.num_frames = g.num_frames;
  m.rows[0] = std::move(g.body);
  m.rows[1] = std::move(g.hand);
  m.rows[2] = std::move(g.face);
  return m;
}

// The run's experts' reconstruction of a sample's motion, cut to whole tokens (the codes the
// GPT stage trains on, decoded).
Result<OwnedMotion> reconstruct(TrainedModels& models, const data::PackedSampleView& s,
                                const int dims[3]) {
  const MotionRows in = motion_rows(s);
  OwnedMotion out;
  try {
    torch::NoGradGuard no_grad;
    for (int p = 0; p < 3; ++p) {
      if (models.vq[p].is_empty() || in.rows[p] == nullptr) continue;
      train::FrozenExpert expert{models.vq[p], models.norm[p]};
      const std::vector<std::int64_t> codes = train::encode_sample(
          expert, s, static_cast<models::Modality>(p), static_cast<std::size_t>(dims[p]),
          1 << models.vq[p]->config().down_t);
      if (codes.empty()) continue;
      const torch::Tensor y =
          models.norm[p]
              ->denormalize(models.vq[p]->decode(torch::tensor(codes).unsqueeze(0))[0])
              .contiguous();
      out.num_frames = static_cast<int>(y.size(0));
      out.rows[p].assign(y.data_ptr<float>(), y.data_ptr<float>() + y.numel());
    }
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "reconstructing %.*s: %s",
                         static_cast<int>(s.id.size()), s.id.data(), e.what());
  }
  return out;
}

// The extractor at `path`, or one trained on `dataset` and saved there.
Result<FeatureExtractor> obtain_extractor(const std::string& path,
                                          const data::PackedDataset& dataset,
                                          ExtractorOptions options, ExtractorKind kind,
                                          const EvalRunOptions& run) {
  if (std::filesystem::exists(path)) {
    Result<FeatureExtractor> loaded = FeatureExtractor::load(path);
    if (!loaded.ok()) return loaded.status();
    if (loaded.value().kind() != kind) {
      return Status::error(StatusCode::kInvalidFile, "%s is a %s extractor, not %s", path.c_str(),
                           extractor_kind_name(loaded.value().kind()), extractor_kind_name(kind));
    }
    return loaded;
  }
  options.kind = kind;
  const std::string what = std::string("training extractor ") + extractor_kind_name(kind);
  if (run.progress) {
    options.progress = [&](int step, int steps, float) { run.progress(what, step, steps); };
  }
  T2MX_ASSIGN_OR_RETURN(FeatureExtractor trained, FeatureExtractor::train(dataset, options));
  T2MX_RETURN_IF_ERROR(trained.save(path));
  return trained;
}

std::vector<data::TrackLabel> track_labels(const data::PackedSampleView& s) {
  std::vector<data::TrackLabel> out;
  for (const data::PackedLabelView& l : s.labels) out.push_back({l.track, l.label});
  return out;
}

// Truth and prediction of every label span of `truth` mapped onto `motion` by length.
struct LabelScores {
  std::vector<int> truth[kNumEvalParts], predicted[kNumEvalParts];
};
void score_labels(const LabelClassifier& classifier, const data::PackedSampleView& truth,
                  const MotionRows& motion, const int dims[3], LabelScores* scores) {
  if (motion.num_frames <= 0) return;
  for (const data::PackedLabelView& l : truth.labels) {
    const PartLabel label = part_label(l.track, l.label);
    const int p = static_cast<int>(label.part);
    const int index = classifier.vocabulary(label.part).index_of(label.name);
    if (!classifier.has_part(label.part) || motion.rows[p] == nullptr || index < 0) continue;
    const double scale = static_cast<double>(motion.num_frames) / std::max(1, truth.num_frames);
    const int begin = static_cast<int>(l.begin_frame * scale);
    const int end = std::max(begin + 1, static_cast<int>(l.end_frame * scale));
    scores->truth[p].push_back(index);
    scores->predicted[p].push_back(classifier.predict(label.part, motion.rows[p], motion.num_frames,
                                                      dims[p], label.column_offset, begin, end));
  }
}

// Every repetition's value of each figure of one row.
struct RowValues {
  std::vector<double> r_precision[3], mm_dist, fid, diversity, multimodality;
  std::vector<double> balanced[kNumEvalParts], balanced_by_seen[kSeenUnseen][kNumEvalParts];
  std::vector<double> pair_r[kNumPairs], pair_mm[kNumPairs], pair_fid[kNumPairs];
};

EmbeddingMatrix side_by_side(const EmbeddingMatrix& a, const EmbeddingMatrix& b) {
  EmbeddingMatrix out(a.rows(), a.cols() + b.cols());
  out << a, b;
  return out;
}

struct Scored {
  std::vector<std::size_t> samples;
  std::vector<std::string> captions;
  std::vector<bool> unseen;
  EmbeddingMatrix texts;
  EmbeddingMatrix real_motion;            // text_motion tower b of the real row
  EmbeddingMatrix real_pairs[kNumPairs];  // both towers side by side, real row
};

// Measures one repetition of one row.
void measure(const std::vector<MotionRows>& motions, bool is_real, const Scored& scored,
             const data::PackedDataset& dataset, const FeatureExtractor& text_motion,
             const std::vector<FeatureExtractor>& pairs, const LabelClassifier& classifier,
             const int dims[3], std::mt19937_64* random, QualityRow* row, RowValues* values) {
  const EmbeddingMatrix m = text_motion.embed_motions(motions, true);
  const std::vector<int> order = distinct_caption_order(scored.captions, kBatch, random);
  if (!order.empty()) {  // else too few distinct captions for one batch: reported as "-"
    const std::vector<double> r =
        r_precision(select_rows(scored.texts, order), select_rows(m, order), kBatch, 3);
    for (int k = 0; k < 3; ++k) values->r_precision[k].push_back(r[k]);
  }
  values->mm_dist.push_back(matching_score(scored.texts, m));
  if (!is_real) values->fid.push_back(fid(scored.real_motion, m));
  values->diversity.push_back(diversity(m, kDiversityPairs, random));

  LabelScores labels, by_seen[kSeenUnseen];
  for (std::size_t i = 0; i < scored.samples.size(); ++i) {
    const data::PackedSampleView s = dataset.sample(scored.samples[i]);
    score_labels(classifier, s, motions[i], dims, &labels);
    score_labels(classifier, s, motions[i], dims, &by_seen[scored.unseen[i] ? 1 : 0]);
  }
  for (int p = 0; p < kNumEvalParts; ++p) {
    const int classes =
        static_cast<int>(classifier.vocabulary(static_cast<EvalPart>(p)).names.size());
    row->accuracy[p] = score_predictions(labels.truth[p], labels.predicted[p], classes);
    values->balanced[p].push_back(row->accuracy[p].balanced);
    for (int u = 0; u < kSeenUnseen; ++u) {
      if (by_seen[u].truth[p].empty()) continue;
      values->balanced_by_seen[u][p].push_back(
          score_predictions(by_seen[u].truth[p], by_seen[u].predicted[p], classes).balanced);
    }
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const EmbeddingMatrix a = pairs[k].embed_motions(motions, false);
    const EmbeddingMatrix b = pairs[k].embed_motions(motions, true);
    std::vector<int> shuffled(static_cast<std::size_t>(a.rows()));
    for (std::size_t i = 0; i < shuffled.size(); ++i) shuffled[i] = static_cast<int>(i);
    std::shuffle(shuffled.begin(), shuffled.end(), *random);
    values->pair_r[k].push_back(
        r_precision(select_rows(a, shuffled), select_rows(b, shuffled), kBatch, 1)[0]);
    values->pair_mm[k].push_back(matching_score(a, b));
    if (!is_real) values->pair_fid[k].push_back(fid(scored.real_pairs[k], side_by_side(a, b)));
  }
}

void summarize(const RowValues& v, QualityRow* row) {
  for (int k = 0; k < 3; ++k) row->r_precision[k] = summarize_repetitions(v.r_precision[k]);
  row->mm_dist = summarize_repetitions(v.mm_dist);
  row->fid = summarize_repetitions(v.fid);
  row->diversity = summarize_repetitions(v.diversity);
  row->multimodality = summarize_repetitions(v.multimodality);
  for (int p = 0; p < kNumEvalParts; ++p) {
    row->balanced[p] = summarize_repetitions(v.balanced[p]);
    for (int u = 0; u < kSeenUnseen; ++u)
      row->balanced_by_seen[u][p] = summarize_repetitions(v.balanced_by_seen[u][p]);
  }
  for (int k = 0; k < kNumPairs; ++k) {
    row->pair_r_precision[k] = summarize_repetitions(v.pair_r[k]);
    row->pair_mm_dist[k] = summarize_repetitions(v.pair_mm[k]);
    row->pair_fid[k] = summarize_repetitions(v.pair_fid[k]);
  }
}

}  // namespace

bool is_quality_row(const std::string& name) {
  return name == "real" || name == "vq" || name == "retrieval" || name == "generated" ||
         name == "runtime";
}

Result<EvalRunReport> run_evaluation(const EvalRunOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  for (const std::string& r : options.rows) {
    if (!is_quality_row(r)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "unknown row '%s' (real, vq, retrieval, generated, runtime)", r.c_str());
    }
    if (r == "runtime" && options.runtime_model.empty()) {
      return Status::error(StatusCode::kInvalidArgument,
                           "the runtime row needs the run converted to a .t2mx (--runtime-model)");
    }
  }
  if (options.repeats < 1) {
    return Status::error(StatusCode::kInvalidArgument, "repeats must be >= 1");
  }
  if (!std::filesystem::is_directory(options.run_dir)) {  // before minutes of judge training
    return Status::error(StatusCode::kNotFound, "--run %s: no such folder",
                         options.run_dir.c_str());
  }
  train::configure_cpu_threads(options.threads);
  T2MX_ASSIGN_OR_RETURN(data::PackedDataset dataset, data::PackedDataset::open(options.data));
  const data::PackedHeader& header = dataset.header();
  const int dims[3] = {static_cast<int>(header.body_dim), static_cast<int>(header.hand_dim),
                       static_cast<int>(header.face_dim)};
  // The runtime's file is checked (its run, the data's layout) before minutes of judge training.
  std::optional<RuntimeGenerator> runtime;
  if (std::find(options.rows.begin(), options.rows.end(), "runtime") != options.rows.end()) {
    if (dims[0] != motion::kBodyFeatureDim || dims[1] != motion::kHandFeatureDim ||
        dims[2] != motion::kFaceFeatureDim) {
      return Status::error(StatusCode::kFailedPrecondition,
                           "%s has features of %d / %d / %d values, the runtime's are %d / %d / %d",
                           options.data.c_str(), dims[0], dims[1], dims[2], motion::kBodyFeatureDim,
                           motion::kHandFeatureDim, motion::kFaceFeatureDim);
    }
    T2MX_ASSIGN_OR_RETURN(RuntimeGenerator g,
                          RuntimeGenerator::open(options.runtime_model, options.run_dir));
    runtime.emplace(std::move(g));
  }
  EvalRunReport report;
  report.repeats = options.repeats;

  // The judges first: label classifier and feature extractors, each trained once and kept.
  Result<LabelClassifier> loaded = options.classifier.empty()
                                       ? LabelClassifier::train(dataset, options.classifier_options)
                                       : LabelClassifier::load(options.classifier);
  if (!loaded.ok()) return loaded.status().with_context("label classifier");
  const LabelClassifier classifier = std::move(loaded).value();
  report.classifier_path = options.classifier;
  if (options.classifier.empty()) {
    report.classifier_path = options.run_dir + "/label_classifier.ckpt";
    T2MX_RETURN_IF_ERROR(classifier.save(report.classifier_path));
  }
  for (int p = 0; p < kNumEvalParts; ++p) {
    report.chance_classes[p] =
        static_cast<int>(classifier.vocabulary(static_cast<EvalPart>(p)).names.size());
  }
  const std::string folder = !options.extractors.empty()
                                 ? options.extractors
                                 : std::filesystem::path(options.data).parent_path().string();
  const std::string prefix = (folder.empty() ? std::string(".") : folder) + "/";
  const std::string text_path = prefix + "text_motion.extractor";
  T2MX_ASSIGN_OR_RETURN(FeatureExtractor text_motion,
                        obtain_extractor(text_path, dataset, options.extractor_options,
                                         ExtractorKind::kTextMotion, options));
  report.extractor_paths.push_back(text_path);
  std::vector<FeatureExtractor> pairs;
  for (int k = 0; options.pairs && k < kNumPairs; ++k) {
    const std::string path = prefix + extractor_kind_name(kPairKinds[k]) + ".extractor";
    T2MX_ASSIGN_OR_RETURN(
        FeatureExtractor e,
        obtain_extractor(path, dataset, options.extractor_options, kPairKinds[k], options));
    pairs.push_back(std::move(e));
    report.extractor_paths.push_back(path);
  }

  // The scored captions, and which of them show a label combination training never saw.
  std::set<std::string> seen_combinations;
  std::vector<std::string> train_captions;
  std::vector<std::size_t> train_samples;
  for (std::size_t i = 0; i < dataset.num_samples(); ++i) {
    const data::PackedSampleView s = dataset.sample(i);
    if (s.split != data::Split::kTrain) continue;
    for (std::string& c : data::label_combinations(track_labels(s)))
      seen_combinations.insert(std::move(c));
    if (!s.texts.empty() && s.body != nullptr) {
      train_captions.emplace_back(s.texts[0]);
      train_samples.push_back(i);
    }
  }
  Scored scored;
  for (const std::size_t i : text_motion.usable_samples(dataset, options.split)) {
    if (options.max_captions > 0 && static_cast<int>(scored.samples.size()) >= options.max_captions)
      break;
    const data::PackedSampleView s = dataset.sample(i);
    bool unseen = false;
    for (const std::string& c : data::label_combinations(track_labels(s)))
      unseen = unseen || seen_combinations.count(c) == 0;
    scored.samples.push_back(i);
    scored.captions.emplace_back(s.texts[0]);
    scored.unseen.push_back(unseen);
    report.unseen_captions += unseen ? 1 : 0;
  }
  report.captions = static_cast<int>(scored.samples.size());
  if (report.captions < kBatch) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s: %d scorable held-out captions (whole-body motion with a caption), "
                         "fewer than one R-precision batch of %d",
                         options.data.c_str(), report.captions, kBatch);
  }
  scored.texts = text_motion.embed_texts(scored.captions);
  std::vector<MotionRows> real;
  for (const std::size_t i : scored.samples) real.push_back(motion_rows(dataset.sample(i)));
  scored.real_motion = text_motion.embed_motions(real, true);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    scored.real_pairs[k] =
        side_by_side(pairs[k].embed_motions(real, false), pairs[k].embed_motions(real, true));
  }

  bool needs_models = false;
  for (const std::string& r : options.rows)
    needs_models = needs_models || r == "vq" || r == "generated";
  TrainedModels models;
  if (needs_models) {
    T2MX_ASSIGN_OR_RETURN(TrainedModels m, load_trained_models(options.run_dir, dims));
    models = std::move(m);
  }
  Result<text::ClipTokenizer> tokenizer =
      text::load_clip_tokenizer(train::default_clip_merges_path());
  if (!tokenizer.ok()) return tokenizer.status().with_context("CLIP merges");

  std::mt19937_64 random(options.generation.seed * 31 + 17);
  for (const std::string& name : options.rows) {
    QualityRow row;
    row.name = name;
    row.has_pairs = !pairs.empty();
    RowValues values;
    std::vector<OwnedMotion> owned_motions;
    std::vector<MotionRows> motions;
    if (name == "real") {
      motions = real;
    } else if (name == "retrieval") {
      const CaptionRetrieval retrieval(train_captions);
      for (const std::string& c : scored.captions) {
        motions.push_back(motion_rows(dataset.sample(train_samples[retrieval.nearest(c)])));
      }
    } else if (name == "vq") {
      for (int p = 0; p < 3; ++p) row.made[p] = !models.vq[p].is_empty();
      for (std::size_t i = 0; i < scored.samples.size(); ++i) {
        T2MX_ASSIGN_OR_RETURN(OwnedMotion m,
                              reconstruct(models, dataset.sample(scored.samples[i]), dims));
        owned_motions.push_back(std::move(m));
        if (options.progress)
          options.progress("vq reconstruction", static_cast<int>(i) + 1, report.captions);
      }
      for (const OwnedMotion& m : owned_motions) motions.push_back(m.view());
    }
    // The generated rows: the run's LibTorch models (in batches), or the device runtime's file
    // of them (one session, a motion at a time: it is fast).
    const auto generate_batch =
        [&](const std::vector<std::string_view>& captions,
            const std::vector<GenerationOptions>& g) -> Result<std::vector<GeneratedMotion>> {
      if (name != "runtime") return generate_motions(models, tokenizer.value(), captions, g);
      std::vector<GeneratedMotion> out;
      for (std::size_t i = 0; i < captions.size(); ++i) {
        T2MX_ASSIGN_OR_RETURN(GeneratedMotion m, runtime->generate(captions[i], g[i]));
        out.push_back(std::move(m));
      }
      return out;
    };
    for (int repeat = 0; repeat < options.repeats; ++repeat) {
      if (name == "generated" || name == "runtime") {
        for (int p = 0; p < 3; ++p)
          row.made[p] = name == "runtime" ? runtime->makes(p) : !models.vq[p].is_empty();
        owned_motions.clear();
        motions.clear();
        for (std::size_t first = 0; first < scored.captions.size(); first += kGenerationBatch) {
          const std::size_t last = std::min(first + kGenerationBatch, scored.captions.size());
          std::vector<std::string_view> captions;
          std::vector<GenerationOptions> batch;
          for (std::size_t i = first; i < last; ++i) {
            GenerationOptions g = options.generation;
            g.seed = options.generation.seed + static_cast<std::uint64_t>(repeat) * 1000003u + i;
            captions.push_back(scored.captions[i]);
            batch.push_back(g);
          }
          T2MX_ASSIGN_OR_RETURN(std::vector<GeneratedMotion> made, generate_batch(captions, batch));
          for (GeneratedMotion& m : made) owned_motions.push_back(owned(std::move(m)));
          if (options.progress) {
            options.progress(name + ", repeat " + std::to_string(repeat + 1) + "/" +
                                 std::to_string(options.repeats),
                             static_cast<int>(last), report.captions);
          }
        }
        for (const OwnedMotion& m : owned_motions) motions.push_back(m.view());
        const int mm = std::min(options.mm_captions, report.captions);
        if (mm > 0 && options.mm_generations >= 2) {
          std::vector<EmbeddingMatrix> generations;
          for (int t = 0; t < mm; ++t) {
            std::vector<std::string_view> captions;
            std::vector<GenerationOptions> batch;
            for (int k = 0; k < options.mm_generations; ++k) {
              GenerationOptions g = options.generation;
              g.seed = options.generation.seed + 0x9E3779B9u +
                       (static_cast<std::uint64_t>(repeat) * 4096u + t) * 64u + k;
              captions.push_back(scored.captions[static_cast<std::size_t>(t)]);
              batch.push_back(g);
            }
            T2MX_ASSIGN_OR_RETURN(std::vector<GeneratedMotion> made,
                                  generate_batch(captions, batch));
            std::vector<OwnedMotion> own;
            std::vector<MotionRows> views;
            for (GeneratedMotion& m : made) own.push_back(owned(std::move(m)));
            for (const OwnedMotion& m : own) views.push_back(m.view());
            generations.push_back(text_motion.embed_motions(views, true));
            if (options.progress) options.progress("multimodality", t + 1, mm);
          }
          values.multimodality.push_back(multimodality(generations, kMultimodalityPairs, &random));
        }
      }
      measure(motions, name == "real", scored, dataset, text_motion, pairs, classifier, dims,
              &random, &row, &values);
    }
    summarize(values, &row);
    report.rows.push_back(std::move(row));
  }
  report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

}  // namespace t2mx::eval
