// The per-part label classifier (label_classifier.h).
#include "training/eval/label_classifier.h"

#include <algorithm>
#include <map>
#include <random>
#include <sstream>

#include <torch/torch.h>

#include "training/eval/tensor_values.h"
#include "training/train/checkpoint.h"

namespace t2mx::eval {
namespace {

constexpr float kMinStd = 1e-2f;  // floors rest-pose channels so a constant column stays finite
const char* const kStage = "label_classifier";
// Version of the class naming (label_windows.h): 2 keeps the body action's side in its class.
const char* const kClassNaming = "2";

class PartClassifierNetImpl : public torch::nn::Module {
 public:
  // input_dim: the part's columns (part_input_dim); row_dim: its modality's full row width.
  PartClassifierNetImpl(int input_dim, int row_dim, int channels, int classes) {
    namespace nn = torch::nn;
    conv1 =
        register_module("conv1", nn::Conv1d(nn::Conv1dOptions(input_dim, channels, 5).padding(2)));
    conv2 = register_module(
        "conv2", nn::Conv1d(nn::Conv1dOptions(channels, channels, 5).stride(2).padding(2)));
    conv3 =
        register_module("conv3", nn::Conv1d(nn::Conv1dOptions(channels, channels, 3).padding(1)));
    head = register_module("head", nn::Linear(2 * channels, classes));
    mean = register_buffer("mean", torch::zeros({row_dim}));
    stddev = register_buffer("stddev", torch::ones({row_dim}));
  }
  // x (B, window, input_dim), already normalised -> (B, classes) logits.
  torch::Tensor forward(const torch::Tensor& x) {
    torch::Tensor h = torch::relu(conv1->forward(x.permute({0, 2, 1})));
    h = torch::relu(conv2->forward(h));
    h = torch::relu(conv3->forward(h));
    const torch::Tensor pooled = torch::cat({h.mean(2), std::get<0>(h.max(2))}, 1);
    return head->forward(pooled);
  }

  torch::nn::Conv1d conv1{nullptr}, conv2{nullptr}, conv3{nullptr};
  torch::nn::Linear head{nullptr};
  torch::Tensor mean, stddev;  // the part's modality statistics (full row width)
};
TORCH_MODULE(PartClassifierNet);

struct Part {
  LabelVocabulary vocabulary;
  PartClassifierNet net{nullptr};
  std::vector<float> mean, stddev;  // copies of the buffers for copy_window
  int row_dim = 0;
};

const float* part_rows(const data::PackedSampleView& s, EvalPart part) {
  switch (part) {
    case EvalPart::kBody:
      return s.body;
    case EvalPart::kHand:
      return s.hand;
    case EvalPart::kFace:
      return s.face;
  }
  return nullptr;
}

int part_row_dim(const data::PackedHeader& h, EvalPart part) {
  switch (part) {
    case EvalPart::kBody:
      return static_cast<int>(h.body_dim);
    case EvalPart::kHand:
      return static_cast<int>(h.hand_dim);
    case EvalPart::kFace:
      return static_cast<int>(h.face_dim);
  }
  return 0;
}

const data::ModalityStats& part_stats(const data::NormalizationStats& s, EvalPart part) {
  switch (part) {
    case EvalPart::kBody:
      return s.body;
    case EvalPart::kHand:
      return s.hand;
    case EvalPart::kFace:
      return s.face;
  }
  return s.body;
}

std::string join_lines(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += n + "\n";
  return out;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

}  // namespace

struct LabelClassifier::State {
  ClassifierOptions options;
  Part parts[kNumEvalParts];
};

LabelClassifier::LabelClassifier(std::unique_ptr<State> state) : state_(std::move(state)) {}
LabelClassifier::LabelClassifier(LabelClassifier&&) noexcept = default;
LabelClassifier& LabelClassifier::operator=(LabelClassifier&&) noexcept = default;
LabelClassifier::~LabelClassifier() = default;

bool LabelClassifier::has_part(EvalPart part) const {
  return !state_->parts[static_cast<int>(part)].net.is_empty();
}

const LabelVocabulary& LabelClassifier::vocabulary(EvalPart part) const {
  return state_->parts[static_cast<int>(part)].vocabulary;
}

int LabelClassifier::window() const {
  return state_->options.window;
}

namespace {

// Window starts covering [begin, end): every window/2 frames, the last one ending at `end`.
std::vector<int> window_starts(int begin, int end, int window) {
  std::vector<int> starts;
  if (end - begin <= window) {
    starts.push_back(begin - (window - (end - begin)) / 2);  // centred, edges repeated
    return starts;
  }
  for (int s = begin; s + window <= end; s += std::max(1, window / 2)) starts.push_back(s);
  if (starts.back() + window < end) starts.push_back(end - window);
  return starts;
}

}  // namespace

int LabelClassifier::predict(EvalPart part, const float* rows, int num_frames, int row_dim,
                             int column_offset, int begin, int end) const {
  const Part& p = state_->parts[static_cast<int>(part)];
  const int window = state_->options.window;
  const int width = part_input_dim(part);
  begin = std::clamp(begin, 0, num_frames - 1);
  end = std::clamp(end, begin + 1, num_frames);
  const std::vector<int> starts = window_starts(begin, end, window);
  torch::Tensor batch = torch::empty({static_cast<long>(starts.size()), window, width});
  for (std::size_t i = 0; i < starts.size(); ++i) {
    copy_window(rows, num_frames, row_dim, column_offset, width, starts[i], window, p.mean,
                p.stddev, kMinStd, batch[static_cast<long>(i)].data_ptr<float>());
  }
  torch::NoGradGuard no_grad;
  PartClassifierNet net = p.net;  // a holder sharing the module (forward is not const)
  const torch::Tensor probabilities = torch::softmax(net->forward(batch), 1).mean(0);
  return static_cast<int>(probabilities.argmax().item<std::int64_t>());
}

AccuracyReport LabelClassifier::evaluate(const data::PackedDataset& dataset, data::Split split,
                                         EvalPart part) const {
  std::vector<LabelVocabulary> vocabularies(kNumEvalParts);
  for (int i = 0; i < kNumEvalParts; ++i) vocabularies[i] = state_->parts[i].vocabulary;
  const int count = static_cast<int>(vocabulary(part).names.size());
  std::vector<int> truth, predicted;
  if (has_part(part)) {
    for (const LabelWindow& w :
         collect_windows(dataset, split, vocabularies, state_->options.min_frames)) {
      if (w.part != part) continue;
      const data::PackedSampleView s = dataset.sample(w.sample);
      truth.push_back(w.label);
      predicted.push_back(predict(part, part_rows(s, part), s.num_frames,
                                  part_row_dim(dataset.header(), part), w.column_offset,
                                  w.begin_frame, w.end_frame));
    }
  }
  return score_predictions(truth, predicted, count);
}

Result<LabelClassifier> LabelClassifier::train(const data::PackedDataset& dataset,
                                               const ClassifierOptions& options) {
  auto state = std::make_unique<State>();
  state->options = options;
  const std::vector<LabelVocabulary> vocabularies = collect_vocabularies(dataset);
  const std::vector<LabelWindow> windows =
      collect_windows(dataset, data::Split::kTrain, vocabularies, options.min_frames);
  bool any = false;
  try {
    for (int pi = 0; pi < kNumEvalParts; ++pi) {
      const EvalPart part = static_cast<EvalPart>(pi);
      std::vector<const LabelWindow*> mine;
      for (const LabelWindow& w : windows)
        if (w.part == part) mine.push_back(&w);
      Part& p = state->parts[pi];
      p.vocabulary = vocabularies[pi];
      if (mine.empty() || p.vocabulary.names.empty()) continue;
      any = true;
      torch::manual_seed(options.seed + static_cast<std::uint64_t>(pi));
      std::mt19937_64 random(options.seed * 3 + static_cast<std::uint64_t>(pi));
      const int width = part_input_dim(part);
      p.row_dim = part_row_dim(dataset.header(), part);
      p.net = PartClassifierNet(width, p.row_dim, options.channels,
                                static_cast<int>(p.vocabulary.names.size()));
      const data::ModalityStats& stats = part_stats(dataset.stats(), part);
      p.mean = stats.mean.size() == static_cast<std::size_t>(p.row_dim)
                   ? stats.mean
                   : std::vector<float>(static_cast<std::size_t>(p.row_dim), 0.0f);
      p.stddev = stats.std.size() == static_cast<std::size_t>(p.row_dim)
                     ? stats.std
                     : std::vector<float>(static_cast<std::size_t>(p.row_dim), 1.0f);
      p.net->mean.copy_(torch::tensor(p.mean));
      p.net->stddev.copy_(torch::tensor(p.stddev));
      torch::optim::AdamW optimizer(
          p.net->parameters(),
          torch::optim::AdamWOptions(options.learning_rate).weight_decay(1e-4));
      p.net->train();
      std::uniform_int_distribution<std::size_t> pick(0, mine.size() - 1);
      torch::Tensor batch = torch::empty({options.batch_size, options.window, width});
      torch::Tensor targets = torch::empty({options.batch_size}, torch::kLong);
      for (int step = 0; step < options.steps; ++step) {
        for (int b = 0; b < options.batch_size; ++b) {
          const LabelWindow& w = *mine[pick(random)];
          const data::PackedSampleView s = dataset.sample(w.sample);
          const int span = w.end_frame - w.begin_frame;
          int start = w.begin_frame - std::max(0, options.window - span) / 2;
          if (span > options.window) {
            std::uniform_int_distribution<int> offset(0, span - options.window);
            start = w.begin_frame + offset(random);
          }
          copy_window(part_rows(s, part), s.num_frames, p.row_dim, w.column_offset, width, start,
                      options.window, p.mean, p.stddev, kMinStd, batch[b].data_ptr<float>());
          targets[b] = w.label;
        }
        // Step schedule: the last quarter at a tenth of the rate settles the fit.
        const double lr =
            step < options.steps * 3 / 4 ? options.learning_rate : options.learning_rate * 0.1;
        for (auto& group : optimizer.param_groups())
          static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
        optimizer.zero_grad();
        const torch::Tensor loss = torch::cross_entropy_loss(p.net->forward(batch), targets);
        loss.backward();
        optimizer.step();
      }
      p.net->eval();
    }
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "label classifier training: %s", e.what());
  }
  if (!any) {
    return Status::error(StatusCode::kInvalidArgument,
                         "no train-split label spans of >= %d frames among %zu samples",
                         options.min_frames, dataset.num_samples());
  }
  return LabelClassifier(std::move(state));
}

Status LabelClassifier::save(const std::string& path) const {
  train::CheckpointMeta meta;
  meta.stage = kStage;
  meta.seed = state_->options.seed;
  meta.notes["window"] = std::to_string(state_->options.window);
  meta.notes["channels"] = std::to_string(state_->options.channels);
  meta.notes["min_frames"] = std::to_string(state_->options.min_frames);
  meta.notes["class_naming"] = kClassNaming;
  std::string parts;
  train::CheckpointParts archive;
  archive.torch_cpu_generator = false;
  for (int pi = 0; pi < kNumEvalParts; ++pi) {
    const Part& p = state_->parts[pi];
    if (p.net.is_empty()) continue;
    const std::string name = eval_part_name(static_cast<EvalPart>(pi));
    parts += name + "\n";
    meta.notes["labels_" + name] = join_lines(p.vocabulary.names);
    meta.notes["row_dim_" + name] = std::to_string(p.row_dim);
    archive.modules.emplace_back("classifier_" + name, p.net.ptr().get());
  }
  meta.notes["parts"] = parts;
  return train::save_checkpoint(path, meta, archive);
}

Result<LabelClassifier> LabelClassifier::load(const std::string& path) {
  T2MX_ASSIGN_OR_RETURN(const train::CheckpointMeta meta, train::read_checkpoint_meta(path));
  auto note = [&](const std::string& key, std::string* value) -> Status {
    const auto it = meta.notes.find(key);
    if (it == meta.notes.end()) {
      return Status::error(StatusCode::kInvalidFile, "%s: note '%s' missing", path.c_str(),
                           key.c_str());
    }
    *value = it->second;
    return Status::success();
  };
  auto number = [&](const std::string& key, int* value) -> Status {
    std::string text;
    T2MX_RETURN_IF_ERROR(note(key, &text));
    try {
      *value = std::stoi(text);
    } catch (const std::exception&) {
      return Status::error(StatusCode::kInvalidFile, "%s: note '%s' is not a number", path.c_str(),
                           key.c_str());
    }
    return Status::success();
  };
  const auto naming = meta.notes.find("class_naming");
  if (naming == meta.notes.end() || naming->second != kClassNaming) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: classes named by an older rule (body actions without their side); "
                         "delete it to train a new one",
                         path.c_str());
  }
  auto state = std::make_unique<State>();
  T2MX_RETURN_IF_ERROR(number("window", &state->options.window));
  T2MX_RETURN_IF_ERROR(number("channels", &state->options.channels));
  T2MX_RETURN_IF_ERROR(number("min_frames", &state->options.min_frames));
  std::string parts;
  T2MX_RETURN_IF_ERROR(note("parts", &parts));
  train::CheckpointParts archive;
  archive.torch_cpu_generator = false;
  for (const std::string& name : split_lines(parts)) {
    int pi = -1;
    for (int i = 0; i < kNumEvalParts; ++i)
      if (name == eval_part_name(static_cast<EvalPart>(i))) pi = i;
    if (pi < 0) {
      return Status::error(StatusCode::kInvalidFile, "%s: note 'parts' names unknown part '%s'",
                           path.c_str(), name.c_str());
    }
    Part& p = state->parts[pi];
    std::string labels;
    T2MX_RETURN_IF_ERROR(note("labels_" + name, &labels));
    T2MX_RETURN_IF_ERROR(number("row_dim_" + name, &p.row_dim));
    p.vocabulary.names = split_lines(labels);
    if (p.vocabulary.names.empty() || p.row_dim <= 0) {
      return Status::error(StatusCode::kInvalidFile, "%s: part '%s' has no classes or rows",
                           path.c_str(), name.c_str());
    }
    p.net = PartClassifierNet(part_input_dim(static_cast<EvalPart>(pi)), p.row_dim,
                              state->options.channels, static_cast<int>(p.vocabulary.names.size()));
    archive.modules.emplace_back("classifier_" + name, p.net.ptr().get());
  }
  T2MX_RETURN_IF_ERROR(train::load_checkpoint(path, archive, kStage).status());
  for (Part& p : state->parts) {
    if (p.net.is_empty()) continue;
    p.mean = tensor_values(p.net->mean);
    p.stddev = tensor_values(p.net->stddev);
    p.net->eval();
  }
  return LabelClassifier(std::move(state));
}

}  // namespace t2mx::eval
