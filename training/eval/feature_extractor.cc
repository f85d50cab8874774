// The evaluator's contrastive feature extractors (feature_extractor.h).
#include "training/eval/feature_extractor.h"

#include <algorithm>
#include <random>
#include <sstream>

#include <torch/torch.h>

#include "training/eval/caption_words.h"
#include "training/eval/tensor_values.h"
#include "training/train/checkpoint.h"

namespace t2mx::eval {
namespace {

constexpr float kMinStd = 1e-2f;           // as the label classifier: rest-pose columns stay finite
constexpr double kRelativeStdFloor = 0.1;  // of the part's mean column std (copy_stats)
constexpr float kTemperature = 0.1f;
constexpr int kEmbedChunk = 64;  // rows per forward pass when embedding

struct KindParts {
  bool text = false;      // tower a reads captions
  std::vector<int> a, b;  // parts (0 body, 1 hand, 2 face) of each motion tower
};

KindParts kind_parts(ExtractorKind kind) {
  switch (kind) {
    case ExtractorKind::kTextMotion:
      return {true, {}, {0, 1, 2}};
    case ExtractorKind::kBodyHand:
      return {false, {0}, {1}};
    case ExtractorKind::kBodyFace:
      return {false, {0}, {2}};
    case ExtractorKind::kHandFace:
      return {false, {1}, {2}};
  }
  return {};
}

// Final hidden states of both directions of a one-layer BiGRU over the valid steps.
torch::Tensor bigru_summary(torch::nn::GRU& gru, const torch::Tensor& x,
                            const torch::Tensor& lengths) {
  const auto packed = torch::nn::utils::rnn::pack_padded_sequence(x, lengths, true, false);
  const torch::Tensor h = std::get<1>(gru->forward_with_packed_input(packed));  // (2, B, H)
  return torch::cat({h[0], h[1]}, 1);
}

class MotionTowerImpl : public torch::nn::Module {
 public:
  MotionTowerImpl(int input_dim, int width) {
    namespace nn = torch::nn;
    conv1 = register_module(
        "conv1", nn::Conv1d(nn::Conv1dOptions(input_dim, width, 4).stride(2).padding(1)));
    conv2 = register_module("conv2",
                            nn::Conv1d(nn::Conv1dOptions(width, width, 4).stride(2).padding(1)));
    gru = register_module(
        "gru", nn::GRU(nn::GRUOptions(width, width).batch_first(true).bidirectional(true)));
    head = register_module("head", nn::Linear(2 * width, width));
  }
  // x (B, T, input_dim) normalised, zero past each length; lengths (B) multiples of 4.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& lengths) {
    torch::Tensor h = torch::leaky_relu(conv1->forward(x.permute({0, 2, 1})), 0.2);
    // Steps past each half length are zeroed, as padding would be for the motion alone: else
    // conv2 would read a step conv1 computed from the last real frames, and an embedding would
    // depend on the batch it is in.
    const torch::Tensor valid = torch::arange(h.size(2), torch::kLong).unsqueeze(0) <
                                torch::floor_divide(lengths, 2).unsqueeze(1);
    h = h * valid.unsqueeze(1).to(h.dtype());
    h = torch::leaky_relu(conv2->forward(h), 0.2).permute({0, 2, 1});
    return torch::nn::functional::normalize(
        head->forward(bigru_summary(gru, h, torch::floor_divide(lengths, 4))),
        torch::nn::functional::NormalizeFuncOptions().dim(1));
  }
  torch::nn::Conv1d conv1{nullptr}, conv2{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Linear head{nullptr};
};
TORCH_MODULE(MotionTower);

class TextTowerImpl : public torch::nn::Module {
 public:
  TextTowerImpl(int vocabulary, int width) {
    namespace nn = torch::nn;
    embedding = register_module(
        "embedding",
        nn::Embedding(
            nn::EmbeddingOptions(vocabulary, width).padding_idx(WordVocabulary::kPadding)));
    gru = register_module(
        "gru", nn::GRU(nn::GRUOptions(width, width).batch_first(true).bidirectional(true)));
    head = register_module("head", nn::Linear(2 * width, width));
  }
  // ids (B, L) padded with kPadding; lengths (B) >= 1.
  torch::Tensor forward(const torch::Tensor& ids, const torch::Tensor& lengths) {
    return torch::nn::functional::normalize(
        head->forward(bigru_summary(gru, embedding->forward(ids), lengths)),
        torch::nn::functional::NormalizeFuncOptions().dim(1));
  }
  torch::nn::Embedding embedding{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Linear head{nullptr};
};
TORCH_MODULE(TextTower);

// The dataset's feature statistics, saved with the extractor.
class PartStatsImpl : public torch::nn::Module {
 public:
  explicit PartStatsImpl(const int dims[3]) {
    for (int p = 0; p < 3; ++p) {
      mean[p] = register_buffer("mean_" + std::to_string(p), torch::zeros({dims[p]}));
      stddev[p] = register_buffer("std_" + std::to_string(p), torch::ones({dims[p]}));
    }
  }
  torch::Tensor mean[3], stddev[3];
};
TORCH_MODULE(PartStats);

}  // namespace

MotionRows motion_rows(const data::PackedSampleView& sample) {
  MotionRows m;
  m.num_frames = sample.num_frames;
  m.rows[0] = sample.body;
  m.rows[1] = sample.hand;
  m.rows[2] = sample.face;
  return m;
}

struct FeatureExtractor::State {
  ExtractorOptions options;
  KindParts parts;
  int dims[3] = {0, 0, 0};
  WordVocabulary words;
  TextTower text{nullptr};
  MotionTower motion_a{nullptr}, motion_b{nullptr};
  PartStats stats{nullptr};
  std::vector<float> mean[3], stddev[3];  // copies of the stats, floored

  int input_dim(const std::vector<int>& parts) const {
    int d = 0;
    for (const int p : parts) d += dims[p];
    return d;
  }

  void build_modules() {
    const int width = options.width;
    if (parts.text) text = TextTower(words.size(), width);
    if (!parts.a.empty()) motion_a = MotionTower(input_dim(parts.a), width);
    motion_b = MotionTower(input_dim(parts.b), width);
    stats = PartStats(dims);
  }

  // Each column's std is floored at a tenth of its part's mean column std: a near-constant
  // column (a rest-pose channel, a finger the data barely moves) would otherwise turn a
  // decoder's millimetre errors into the largest distances, and any decoded motion (VQ,
  // generated) would look far from real for a reason no one can see.
  void copy_stats() {
    for (int p = 0; p < 3; ++p) {
      mean[p] = tensor_values(stats->mean[p]);
      stddev[p] = tensor_values(stats->stddev[p]);
      double typical = 0.0;
      for (const float s : stddev[p]) typical += s;
      typical /= std::max<std::size_t>(stddev[p].size(), 1);
      const float floor = std::max(kMinStd, static_cast<float>(kRelativeStdFloor * typical));
      for (float& s : stddev[p]) s = std::max(s, floor);
    }
  }

  torch::nn::Module* tower_a() {
    return parts.text ? static_cast<torch::nn::Module*>(text.ptr().get()) : motion_a.ptr().get();
  }

  // Frames [start, start + frames) of each motion, normalised, zero-padded to the longest;
  // frames are cut to a multiple of 4.
  std::pair<torch::Tensor, torch::Tensor> motion_batch(const std::vector<MotionRows>& motions,
                                                       const std::vector<int>& starts,
                                                       const std::vector<int>& frames,
                                                       const std::vector<int>& parts_of) const {
    const long count = static_cast<long>(motions.size());
    const int longest = *std::max_element(frames.begin(), frames.end());
    const int width = input_dim(parts_of);
    torch::Tensor x = torch::zeros({count, longest, width});
    torch::Tensor lengths = torch::empty({count}, torch::kLong);
    for (long i = 0; i < count; ++i) {
      float* out = x[i].data_ptr<float>();
      const MotionRows& m = motions[static_cast<std::size_t>(i)];
      for (int t = 0; t < frames[i]; ++t) {
        int column = 0;
        for (const int p : parts_of) {
          const float* row = m.rows[p];
          if (row != nullptr) {  // a missing part stays zero: the train mean
            row += static_cast<std::size_t>(starts[i] + t) * dims[p];
            for (int c = 0; c < dims[p]; ++c)
              out[static_cast<std::size_t>(t) * width + column + c] =
                  (row[c] - mean[p][c]) / stddev[p][c];
          }
          column += dims[p];
        }
      }
      lengths[i] = frames[i];
    }
    return {x, lengths};
  }

  std::pair<torch::Tensor, torch::Tensor> text_batch(
      const std::vector<std::string>& captions) const {
    std::vector<std::vector<int>> ids;
    std::size_t longest = 1;
    for (const std::string& c : captions) {
      ids.push_back(words.ids(c));
      longest = std::max(longest, ids.back().size());
    }
    std::vector<std::int64_t> padded(ids.size() * longest, WordVocabulary::kPadding);
    std::vector<std::int64_t> lengths(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) {
      std::copy(ids[i].begin(), ids[i].end(), padded.begin() + static_cast<long>(i * longest));
      lengths[i] = static_cast<std::int64_t>(ids[i].size());
    }
    return {torch::tensor(padded, torch::kLong)
                .reshape({static_cast<long>(ids.size()), static_cast<long>(longest)}),
            torch::tensor(lengths, torch::kLong)};
  }

  bool usable(const data::PackedSampleView& s) const {
    const MotionRows m = motion_rows(s);
    if (s.num_frames < 4 || (parts.text && s.texts.empty())) return false;
    for (const std::vector<int>* list : {&parts.a, &parts.b})
      for (const int p : *list)
        if (m.rows[p] == nullptr) return false;
    return true;
  }

  std::vector<std::size_t> usable_samples(const data::PackedDataset& dataset,
                                          data::Split split) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < dataset.num_samples(); ++i) {
      const data::PackedSampleView s = dataset.sample(i);
      if (s.split == split && usable(s)) out.push_back(i);
    }
    return out;
  }
};

FeatureExtractor::FeatureExtractor(std::unique_ptr<State> state) : state_(std::move(state)) {}
FeatureExtractor::FeatureExtractor(FeatureExtractor&&) noexcept = default;
FeatureExtractor& FeatureExtractor::operator=(FeatureExtractor&&) noexcept = default;
FeatureExtractor::~FeatureExtractor() = default;

ExtractorKind FeatureExtractor::kind() const {
  return state_->options.kind;
}

std::vector<std::size_t> FeatureExtractor::usable_samples(const data::PackedDataset& dataset,
                                                          data::Split split) const {
  return state_->usable_samples(dataset, split);
}

EmbeddingMatrix FeatureExtractor::embed_texts(const std::vector<std::string>& captions) const {
  EmbeddingMatrix out(static_cast<Eigen::Index>(captions.size()), state_->options.width);
  if (!state_->parts.text) return EmbeddingMatrix(0, state_->options.width);
  torch::NoGradGuard no_grad;
  TextTower tower = state_->text;
  for (std::size_t first = 0; first < captions.size(); first += kEmbedChunk) {
    const std::vector<std::string> chunk(
        captions.begin() + static_cast<long>(first),
        captions.begin() + static_cast<long>(std::min(captions.size(), first + kEmbedChunk)));
    const auto [ids, lengths] = state_->text_batch(chunk);
    const torch::Tensor e = tower->forward(ids, lengths).to(torch::kDouble).contiguous();
    const double* values = e.data_ptr<double>();
    for (long i = 0; i < e.size(0); ++i)
      for (long j = 0; j < e.size(1); ++j)
        out(static_cast<Eigen::Index>(first) + i, j) = values[i * e.size(1) + j];
  }
  return out;
}

EmbeddingMatrix FeatureExtractor::embed_motions(const std::vector<MotionRows>& motions,
                                                bool tower_b) const {
  const int width = state_->options.width;
  if (!tower_b && state_->parts.text) return EmbeddingMatrix(0, width);
  EmbeddingMatrix out(static_cast<Eigen::Index>(motions.size()), width);
  torch::NoGradGuard no_grad;
  MotionTower tower = tower_b ? state_->motion_b : state_->motion_a;
  const std::vector<int>& parts = tower_b ? state_->parts.b : state_->parts.a;
  for (std::size_t first = 0; first < motions.size(); first += kEmbedChunk) {
    const std::size_t last = std::min(motions.size(), first + kEmbedChunk);
    const std::vector<MotionRows> chunk(motions.begin() + static_cast<long>(first),
                                        motions.begin() + static_cast<long>(last));
    // A motion under 4 frames (one downsampled step) is embedded as 4 frames of the mean.
    std::vector<MotionRows> safe = chunk;
    std::vector<int> starts(chunk.size(), 0), frames(chunk.size(), 4);
    for (std::size_t i = 0; i < chunk.size(); ++i) {
      if (chunk[i].num_frames < 4) safe[i] = MotionRows{};
      frames[i] = std::max(4, chunk[i].num_frames / 4 * 4);
    }
    const auto [x, lengths] = state_->motion_batch(safe, starts, frames, parts);
    const torch::Tensor e = tower->forward(x, lengths).to(torch::kDouble).contiguous();
    const double* values = e.data_ptr<double>();
    for (long i = 0; i < e.size(0); ++i)
      for (long j = 0; j < e.size(1); ++j)
        out(static_cast<Eigen::Index>(first) + i, j) = values[i * e.size(1) + j];
  }
  return out;
}

Result<FeatureExtractor> FeatureExtractor::train(const data::PackedDataset& dataset,
                                                 const ExtractorOptions& options) {
  auto state = std::make_unique<State>();
  state->options = options;
  state->parts = kind_parts(options.kind);
  const data::PackedHeader& header = dataset.header();
  state->dims[0] = static_cast<int>(header.body_dim);
  state->dims[1] = static_cast<int>(header.hand_dim);
  state->dims[2] = static_cast<int>(header.face_dim);
  const std::vector<std::size_t> train_samples =
      state->usable_samples(dataset, data::Split::kTrain);
  if (static_cast<int>(train_samples.size()) < options.batch_size) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s extractor: %zu train samples have its parts, fewer than a batch of %d",
                         extractor_kind_name(options.kind), train_samples.size(),
                         options.batch_size);
  }
  std::vector<std::string> captions;
  for (const std::size_t i : train_samples)
    for (const std::string_view t : dataset.sample(i).texts) captions.emplace_back(t);
  if (state->parts.text) state->words = WordVocabulary::build(captions);
  try {
    torch::manual_seed(options.seed);
    state->build_modules();
    const data::NormalizationStats& stats = dataset.stats();
    const data::ModalityStats* part_stats[3] = {&stats.body, &stats.hand, &stats.face};
    for (int p = 0; p < 3; ++p) {
      if (part_stats[p]->mean.size() == static_cast<std::size_t>(state->dims[p]))
        state->stats->mean[p].copy_(torch::tensor(part_stats[p]->mean));
      if (part_stats[p]->std.size() == static_cast<std::size_t>(state->dims[p]))
        state->stats->stddev[p].copy_(torch::tensor(part_stats[p]->std));
    }
    state->copy_stats();
    std::vector<torch::Tensor> parameters = state->motion_b->parameters();
    for (const torch::Tensor& p : state->tower_a()->parameters()) parameters.push_back(p);
    torch::optim::AdamW optimizer(
        parameters, torch::optim::AdamWOptions(options.learning_rate).weight_decay(1e-4));
    std::mt19937_64 random(options.seed * 7 + 3);
    std::uniform_int_distribution<std::size_t> pick(0, train_samples.size() - 1);
    for (int step = 0; step < options.steps; ++step) {
      std::vector<MotionRows> motions;
      std::vector<std::string> texts;
      std::vector<int> starts, frames;
      std::vector<std::size_t> chosen;
      while (static_cast<int>(chosen.size()) < options.batch_size) {
        const std::size_t i = train_samples[pick(random)];
        if (std::find(chosen.begin(), chosen.end(), i) != chosen.end()) continue;
        chosen.push_back(i);
        const data::PackedSampleView s = dataset.sample(i);
        motions.push_back(motion_rows(s));
        const int length = std::min(s.num_frames, options.max_frames) / 4 * 4;
        std::uniform_int_distribution<int> start(0, s.num_frames - length);
        starts.push_back(start(random));
        frames.push_back(length);
        if (state->parts.text) {
          std::uniform_int_distribution<std::size_t> text(0, s.texts.size() - 1);
          texts.emplace_back(s.texts[text(random)]);
        }
      }
      const auto [xb, lb] = state->motion_batch(motions, starts, frames, state->parts.b);
      const torch::Tensor b = state->motion_b->forward(xb, lb);
      torch::Tensor a;
      if (state->parts.text) {
        const auto [ids, lengths] = state->text_batch(texts);
        a = state->text->forward(ids, lengths);
      } else {
        const auto [xa, la] = state->motion_batch(motions, starts, frames, state->parts.a);
        a = state->motion_a->forward(xa, la);
      }
      torch::Tensor logits = torch::matmul(a, b.t()) / kTemperature;
      if (state->parts.text) {  // an equal caption elsewhere in the batch is not a negative
        std::vector<std::uint8_t> same(
            static_cast<std::size_t>(options.batch_size) * options.batch_size, 0);
        for (int i = 0; i < options.batch_size; ++i)
          for (int j = 0; j < options.batch_size; ++j)
            same[static_cast<std::size_t>(i) * options.batch_size + j] =
                i != j && texts[i] == texts[j];
        logits = logits.masked_fill(torch::tensor(same, torch::kUInt8)
                                        .reshape({options.batch_size, options.batch_size})
                                        .to(torch::kBool),
                                    -1e4);
      }
      const torch::Tensor targets = torch::arange(options.batch_size, torch::kLong);
      const torch::Tensor loss = 0.5 * (torch::cross_entropy_loss(logits, targets) +
                                        torch::cross_entropy_loss(logits.t(), targets));
      const double lr =
          step < options.steps * 3 / 4 ? options.learning_rate : options.learning_rate * 0.1;
      for (auto& group : optimizer.param_groups())
        static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
      optimizer.zero_grad();
      loss.backward();
      optimizer.step();
      if (options.progress) options.progress(step + 1, options.steps, loss.item<float>());
    }
    state->motion_b->eval();
    state->tower_a()->eval();
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "%s extractor training: %s",
                         extractor_kind_name(options.kind), e.what());
  }
  return FeatureExtractor(std::move(state));
}

Status FeatureExtractor::save(const std::string& path) const {
  train::CheckpointMeta meta;
  meta.stage = std::string("extractor_") + extractor_kind_name(state_->options.kind);
  meta.seed = state_->options.seed;
  meta.step = state_->options.steps;
  meta.notes["kind"] = extractor_kind_name(state_->options.kind);
  meta.notes["width"] = std::to_string(state_->options.width);
  meta.notes["dims"] = std::to_string(state_->dims[0]) + " " + std::to_string(state_->dims[1]) +
                       " " + std::to_string(state_->dims[2]);
  if (state_->parts.text) {
    std::string words;
    for (const std::string& w : state_->words.words()) words += w + "\n";
    meta.notes["words"] = words;
  }
  train::CheckpointParts archive;
  archive.torch_cpu_generator = false;
  archive.modules = {{"tower_a", state_->tower_a()},
                     {"tower_b", state_->motion_b.ptr().get()},
                     {"stats", state_->stats.ptr().get()}};
  return train::save_checkpoint(path, meta, archive);
}

Result<FeatureExtractor> FeatureExtractor::load(const std::string& path) {
  T2MX_ASSIGN_OR_RETURN(const train::CheckpointMeta meta, train::read_checkpoint_meta(path));
  auto note = [&](const char* key) -> const std::string* {
    const auto it = meta.notes.find(key);
    return it == meta.notes.end() ? nullptr : &it->second;
  };
  auto state = std::make_unique<State>();
  const std::string* kind = note("kind");
  int k = -1;
  for (int i = 0; kind != nullptr && i < kNumExtractorKinds; ++i)
    if (*kind == extractor_kind_name(static_cast<ExtractorKind>(i))) k = i;
  const std::string* width = note("width");
  const std::string* dims = note("dims");
  std::istringstream dims_in(dims == nullptr ? "" : *dims);
  if (k < 0 || width == nullptr ||
      !(dims_in >> state->dims[0] >> state->dims[1] >> state->dims[2]) ||
      std::min({state->dims[0], state->dims[1], state->dims[2]}) <= 0) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: not a feature extractor (notes 'kind', 'width', 'dims' missing or "
                         "malformed)",
                         path.c_str());
  }
  state->options.kind = static_cast<ExtractorKind>(k);
  state->parts = kind_parts(state->options.kind);
  try {
    state->options.width = std::stoi(*width);
  } catch (const std::exception&) {
    return Status::error(StatusCode::kInvalidFile, "%s: note 'width' is not a number",
                         path.c_str());
  }
  if (state->options.width <= 0) {
    return Status::error(StatusCode::kInvalidFile, "%s: note 'width' must be positive",
                         path.c_str());
  }
  if (state->parts.text) {
    const std::string* words = note("words");
    if (words == nullptr) {
      return Status::error(StatusCode::kInvalidFile, "%s: note 'words' missing", path.c_str());
    }
    std::vector<std::string> list;
    std::istringstream in(*words);
    for (std::string w; std::getline(in, w);)
      if (!w.empty()) list.push_back(w);
    state->words = WordVocabulary::from_words(list);
  }
  try {
    state->build_modules();
    train::CheckpointParts archive;
    archive.torch_cpu_generator = false;
    archive.modules = {{"tower_a", state->tower_a()},
                       {"tower_b", state->motion_b.ptr().get()},
                       {"stats", state->stats.ptr().get()}};
    T2MX_RETURN_IF_ERROR(
        train::load_checkpoint(path, archive, std::string("extractor_") + *kind).status());
    state->copy_stats();
    state->motion_b->eval();
    state->tower_a()->eval();
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "loading %s: %s", path.c_str(), e.what());
  }
  return FeatureExtractor(std::move(state));
}

}  // namespace t2mx::eval
