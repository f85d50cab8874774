// Named configurations and the key=value (de)serialiser of ModelConfig. One field table
// (visit_fields) drives both directions, so a field added to a struct is written and read once.
#include "training/models/model_config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace t2mx::models {
namespace {

const char* padding_name(ConvPadding padding) {
  return padding == ConvPadding::kCausal ? "causal" : "symmetric";
}
const char* one_hot_name(ConsistencyOneHot one_hot) {
  return one_hot == ConsistencyOneHot::kGroundTruth ? "ground_truth" : "predicted_argmax";
}

// Calls visit(key, field) for every field of `config`, in the order they are written.
template <class Visitor>
void visit_fields(ModelConfig& c, Visitor&& visit) {
  visit("name", c.name);
  visit("fps", c.fps);
  const char* vq_names[3] = {"body", "hand", "face"};
  VqConfig* vqs[3] = {&c.body, &c.hand, &c.face};
  for (int i = 0; i < 3; ++i) {
    const std::string p = std::string(vq_names[i]) + ".";
    VqConfig& v = *vqs[i];
    visit(p + "input_dim", v.input_dim);
    visit(p + "width", v.width);
    visit(p + "code_dim", v.code_dim);
    visit(p + "codebook_size", v.codebook_size);
    visit(p + "down_t", v.down_t);
    visit(p + "depth", v.depth);
    visit(p + "dilation_growth", v.dilation_growth);
    visit(p + "padding", v.padding);
    visit(p + "causal_right_pad", v.causal_right_pad);
    visit(p + "ema_decay", v.ema_decay);
    visit(p + "commit_beta", v.commit_beta);
    visit(p + "velocity_alpha", v.velocity_alpha);
    visit(p + "velocity_begin", v.velocity_begin);
    visit(p + "velocity_end", v.velocity_end);
  }
  visit("text.vocab_size", c.text.vocab_size);
  visit("text.context_length", c.text.context_length);
  visit("text.width", c.text.width);
  visit("text.layers", c.text.layers);
  visit("text.heads", c.text.heads);
  visit("text.output_dim", c.text.output_dim);
  visit("text.trainable", c.text.trainable);
  visit("text.align_all_parts", c.text.align_all_parts);
  GptConfig& g = c.gpt;
  visit("gpt.codebook_size", g.codebook_size);
  visit("gpt.code_dim", g.code_dim);
  visit("gpt.condition_dim", g.condition_dim);
  visit("gpt.embed_dim", g.embed_dim);
  visit("gpt.heads", g.heads);
  visit("gpt.base_layers", g.base_layers);
  visit("gpt.branch_layers", g.branch_layers);
  visit("gpt.block_size", g.block_size);
  visit("gpt.ff_multiplier", g.ff_multiplier);
  visit("gpt.dropout", g.dropout);
  visit("gpt.plain_token_embedding", g.plain_token_embedding);
  visit("gpt.hand_branch", g.hand_branch);
  visit("gpt.face_branch", g.face_branch);
  visit("gpt.eta_hand", g.eta_hand);
  visit("gpt.eta_face", g.eta_face);
  visit("gpt.pkeep", g.pkeep);
  ConsistencyConfig& k = c.consistency;
  visit("consistency.enabled", k.enabled);
  visit("consistency.hidden_dim", k.hidden_dim);
  visit("consistency.bidirectional", k.bidirectional);
  visit("consistency.feature_dim", k.feature_dim);
  visit("consistency.temperature", k.temperature);
  visit("consistency.lambda_body_hand", k.lambda_body_hand);
  visit("consistency.lambda_body_face", k.lambda_body_face);
  visit("consistency.lambda_hand_face", k.lambda_hand_face);
  visit("consistency.one_hot", k.one_hot);
  visit("consistency.pretrain_steps", k.pretrain_steps);
  visit("consistency.finetune", k.finetune);
  OptimConfig& o = c.optim;
  visit("optim.batch_size", o.batch_size);
  visit("optim.window_frames", o.window_frames);
  for (TrainingStageKind kind :
       {TrainingStageKind::kVq, TrainingStageKind::kText, TrainingStageKind::kGpt}) {
    const std::string p = std::string("optim.") + training_stage_kind_name(kind) + ".";
    StageOptimConfig& s = o.stage(kind);
    visit(p + "learning_rate", s.learning_rate);
    visit(p + "beta1", s.beta1);
    visit(p + "beta2", s.beta2);
    visit(p + "weight_decay", s.weight_decay);
    visit(p + "warmup_steps", s.warmup_steps);
    visit(p + "lr_step_every", s.lr_step_every);
    visit(p + "lr_step_gamma", s.lr_step_gamma);
    visit(p + "steps", s.steps);
  }
}

// Keys of earlier versions (one optimiser for every stage), read so that the config text of an
// older checkpoint still loads and means what it trained with: "optim.<field>" sets that field
// of every stage; "optim.<stage>_steps" is "optim.<stage>.steps".
template <class Visitor>
void visit_legacy_fields(ModelConfig& c, Visitor&& visit) {
  const auto every_stage = [&](const std::string& field, auto member) {
    visit("optim." + field, c.optim.vq.*member, c.optim.text.*member, c.optim.gpt.*member);
  };
  every_stage("learning_rate", &StageOptimConfig::learning_rate);
  every_stage("beta1", &StageOptimConfig::beta1);
  every_stage("beta2", &StageOptimConfig::beta2);
  every_stage("weight_decay", &StageOptimConfig::weight_decay);
  every_stage("warmup_steps", &StageOptimConfig::warmup_steps);
  every_stage("lr_step_every", &StageOptimConfig::lr_step_every);
  every_stage("lr_step_gamma", &StageOptimConfig::lr_step_gamma);
  visit("optim.vq_steps", c.optim.vq.steps, c.optim.vq.steps, c.optim.vq.steps);
  visit("optim.text_steps", c.optim.text.steps, c.optim.text.steps, c.optim.text.steps);
  visit("optim.gpt_steps", c.optim.gpt.steps, c.optim.gpt.steps, c.optim.gpt.steps);
}

struct FieldWriter {
  std::string* out;
  void line(const std::string& key, const std::string& value) { *out += key + "=" + value + "\n"; }
  void operator()(const std::string& key, std::string& v) { line(key, v); }
  void operator()(const std::string& key, int& v) { line(key, std::to_string(v)); }
  void operator()(const std::string& key, bool& v) { line(key, v ? "true" : "false"); }
  void operator()(const std::string& key, float& v) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.9g", static_cast<double>(v));  // exact round trip
    line(key, buffer);
  }
  void operator()(const std::string& key, ConvPadding& v) { line(key, padding_name(v)); }
  void operator()(const std::string& key, ConsistencyOneHot& v) { line(key, one_hot_name(v)); }
};

// Parses one value into the field whose key matches; records whether it matched and any error.
struct FieldReader {
  std::string_view key;
  std::string value;
  bool matched = false;
  Status status;

  void fail(const char* what) {
    status = Status::error(StatusCode::kInvalidArgument, "config key '%.*s': %s '%s'",
                           static_cast<int>(key.size()), key.data(), what, value.c_str());
  }
  bool take(const std::string& k) {
    if (matched || k != key) return false;
    matched = true;
    return true;
  }
  void operator()(const std::string& k, std::string& v) {
    if (take(k)) v = value;
  }
  void operator()(const std::string& k, int& v) {
    if (!take(k)) return;
    char* end = nullptr;
    errno = 0;
    const long parsed = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || errno != 0 || parsed < -2147483647L ||
        parsed > 2147483647L) {
      return fail("not an integer:");
    }
    v = static_cast<int>(parsed);
  }
  void operator()(const std::string& k, float& v) {
    if (!take(k)) return;
    char* end = nullptr;
    const float parsed = std::strtof(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(parsed)) return fail("not a number:");
    v = parsed;
  }
  void operator()(const std::string& k, bool& v) {
    if (!take(k)) return;
    if (value == "true" || value == "1") {
      v = true;
    } else if (value == "false" || value == "0") {
      v = false;
    } else {
      fail("not a boolean:");
    }
  }
  void operator()(const std::string& k, ConvPadding& v) {
    if (!take(k)) return;
    if (value == "symmetric") {
      v = ConvPadding::kSymmetric;
    } else if (value == "causal") {
      v = ConvPadding::kCausal;
    } else {
      fail("expected symmetric or causal, got");
    }
  }
  void operator()(const std::string& k, ConsistencyOneHot& v) {
    if (!take(k)) return;
    if (value == "predicted_argmax") {
      v = ConsistencyOneHot::kPredictedArgmax;
    } else if (value == "ground_truth") {
      v = ConsistencyOneHot::kGroundTruth;
    } else {
      fail("expected predicted_argmax or ground_truth, got");
    }
  }
  // A legacy key that sets one field of every stage (visit_legacy_fields).
  template <class T>
  void operator()(const std::string& k, T& a, T& b, T& c) {
    T parsed = a;
    (*this)(k, parsed);
    if (k == key && status.is_ok()) a = b = c = parsed;
  }
};

// Collects every key a visitor is shown (for "does this text set every key?").
struct KeyLister {
  std::vector<std::string>* keys;
  template <class T>
  void operator()(const std::string& k, T&) {
    keys->push_back(k);
  }
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

VqConfig expert(int input_dim, float velocity_alpha) {
  VqConfig v;
  v.input_dim = input_dim;
  v.velocity_alpha = velocity_alpha;
  if (velocity_alpha == 0.0f) v.velocity_begin = v.velocity_end = 0;
  return v;
}

Status check_positive(const char* key, int value) {
  if (value > 0) return Status::success();
  return Status::error(StatusCode::kInvalidArgument, "config key '%s' must be > 0, is %d", key,
                       value);
}

}  // namespace

const char* modality_name(Modality modality) {
  switch (modality) {
    case Modality::kBody:
      return "body";
    case Modality::kHand:
      return "hand";
    case Modality::kFace:
      return "face";
  }
  return "unknown";
}

const VqConfig& ModelConfig::vq(Modality modality) const {
  return modality == Modality::kBody ? body : modality == Modality::kHand ? hand : face;
}
VqConfig& ModelConfig::vq(Modality modality) {
  return modality == Modality::kBody ? body : modality == Modality::kHand ? hand : face;
}

const char* training_stage_kind_name(TrainingStageKind stage) {
  switch (stage) {
    case TrainingStageKind::kVq:
      return "vq";
    case TrainingStageKind::kText:
      return "text";
    case TrainingStageKind::kGpt:
      return "gpt";
  }
  return "unknown";
}

const StageOptimConfig& OptimConfig::stage(TrainingStageKind kind) const {
  return kind == TrainingStageKind::kVq ? vq : kind == TrainingStageKind::kText ? text : gpt;
}
StageOptimConfig& OptimConfig::stage(TrainingStageKind kind) {
  return kind == TrainingStageKind::kVq ? vq : kind == TrainingStageKind::kText ? text : gpt;
}

ModelConfig paper_config() {
  ModelConfig c;
  c.name = "paper";
  c.body = expert(260, 0.5f);
  c.hand = expert(180, 0.0f);
  c.face = expert(56, 0.0f);
  // Defaults of GptConfig, TextEncoderConfig and ConsistencyConfig are the paper's: 128 tokens +
  // END as targets, so condition + 128 inputs = 129 positions.
  // The experts (§5.1): AdamW at lr 1e-4 with T2M-GPT's VQ settings otherwise (betas 0.9/0.99,
  // 1000 warm-up steps, x0.05 at step 200k of 300k).
  c.optim.vq.learning_rate = 1e-4f;
  c.optim.vq.beta1 = 0.9f;
  c.optim.vq.beta2 = 0.99f;
  c.optim.vq.lr_step_every = 200000;
  // A trainable text encoder (not the paper's: it freezes CLIP) is contrastive pre-training,
  // where the usual AdamW momentum (0.9) serves, not the GPT's 0.5.
  c.optim.text.beta1 = 0.9f;
  c.optim.text.steps = 5000;
  // The consistency extractors are pre-trained on ground-truth token triples, then fine-tuned
  // with the GPT: of jointly trained (the paper's), pre-trained then frozen and pre-trained then
  // fine-tuned, the last matched the generated parts best at 12k sequences; at 44k the other two
  // led it by 0.012-0.019 pair-matching R-precision (one seed each, 0.002 apart) and trailed it
  // by 0.07-0.08 text R-precision; it stays until their further seeds pick the winner (the
  // ablation in docs/quality.md). The struct's default (0) is what configs written before the
  // key existed meant.
  c.consistency.pretrain_steps = 1000;
  // The GPT: AdamW (0.5, 0.99) and T2M-GPT's step schedule, the defaults of StageOptimConfig.
  return c;
}

ModelConfig small_config() {
  ModelConfig c = paper_config();
  c.name = "small";
  for (VqConfig* v : {&c.body, &c.hand, &c.face}) {
    v->width = 64;
    v->code_dim = 64;
    v->codebook_size = 256;
    v->depth = 2;
  }
  c.text.width = 128;
  c.text.layers = 3;
  c.text.heads = 4;
  c.text.output_dim = 128;
  c.text.trainable = true;  // trained jointly with the GPT (no CLIP weights are bundled)
  c.gpt.codebook_size = 256;
  c.gpt.code_dim = 64;
  c.gpt.condition_dim = 128;
  c.gpt.embed_dim = 128;
  c.gpt.heads = 4;
  c.gpt.base_layers = 2;
  c.gpt.branch_layers = 1;
  // The longest synthetic motion (10 s = 300 frames) has 300 / 4 = 75 tokens: 75 codes + END as
  // targets, so every training window starts at the motion's first token and ends at its END,
  // and generation may run as long as the longest training motion (training/train/README.md).
  c.gpt.block_size = 76;
  c.consistency.hidden_dim = 64;
  c.consistency.feature_dim = 64;
  // One direction: the GRUs are most of the step time on a CPU (models_step_benchmark:
  // small/text_gpt_consistency against small_one_direction), and e_t then compares what each
  // branch has produced up to t, which is what streaming can check.
  c.consistency.bidirectional = false;
  c.optim.batch_size = 32;
  // The ~30-minute budget on 2 cores (see the top README for the measured run): a higher lr and
  // a short schedule for every stage (betas below).
  for (StageOptimConfig* s : {&c.optim.vq, &c.optim.text, &c.optim.gpt}) {
    s->learning_rate = 5e-4f;
    s->warmup_steps = 200;
    s->lr_step_every = 3000;
    s->lr_step_gamma = 0.1f;
  }
  c.optim.vq.steps = 2000;
  c.optim.text.steps = 600;
  c.optim.gpt.steps = 3500;
  // Measured (README, "Training the small model"): with this short schedule the experts' and the
  // text encoder's T2M-GPT momentum (beta1 0.9) cost the generated motion most of its body and
  // hand accuracy (0.119 / 0.194 against 0.409 / 0.408 with 0.5, everything else equal), so the
  // small config keeps 0.5 for them; the paper config keeps T2M-GPT's 0.9 for its 300k steps.
  c.optim.vq.beta1 = 0.5f;
  c.optim.text.beta1 = 0.5f;
  return c;
}

ModelConfig humanml3d_config() {
  ModelConfig c = paper_config();
  c.name = "humanml3d";
  c.fps = 20.0f;
  c.body = expert(263, 0.5f);
  c.body.velocity_begin = 4;  // T2M-GPT's "velocity" loss: the local position block of 21 joints
  c.body.velocity_end = 4 + 21 * 3;
  c.gpt.embed_dim = 1024;
  c.gpt.heads = 16;
  c.gpt.base_layers = 9;
  c.gpt.branch_layers = 9;
  c.gpt.block_size = 51;
  c.gpt.plain_token_embedding = true;
  c.gpt.hand_branch = false;
  c.gpt.face_branch = false;
  c.consistency.enabled = false;  // one modality: no pair to be consistent with
  c.consistency.pretrain_steps = 0;
  c.optim.batch_size = 128;
  c.optim.vq.learning_rate = 2e-4f;  // T2M-GPT's VQ-VAE: AdamW (0.9, 0.99) at 2e-4
  c.optim.gpt.beta1 = 0.5f;
  c.optim.gpt.beta2 = 0.9f;  // T2M-GPT's GPT optimiser
  return c;
}

Result<ModelConfig> named_config(std::string_view name) {
  if (name == "paper") return paper_config();
  if (name == "small") return small_config();
  if (name == "humanml3d") return humanml3d_config();
  return Status::error(StatusCode::kInvalidArgument,
                       "config name '%.*s' unknown (paper, small, humanml3d)",
                       static_cast<int>(name.size()), name.data());
}

std::string config_to_text(const ModelConfig& config) {
  ModelConfig copy = config;
  std::string out = "# t2mx model config\n";
  visit_fields(copy, FieldWriter{&out});
  return out;
}

namespace {

struct ConfigLine {
  int number = 0;
  std::string key;
  std::string value;
};

bool is_named_base(std::string_view name) {
  return name == "paper" || name == "small" || name == "humanml3d";
}

// Every key config_to_text writes.
std::vector<std::string> written_keys() {
  ModelConfig config;
  std::vector<std::string> keys;
  visit_fields(config, KeyLister{&keys});
  return keys;
}

bool has_key(const std::vector<ConfigLine>& lines, const std::string& key) {
  for (const ConfigLine& line : lines) {
    if (line.key == key) return true;
  }
  return false;
}

// Whether `lines` set `key`, directly or through a legacy key (visit_legacy_fields):
// optim.<stage>.<field> is also set by optim.<field>, and optim.<stage>.steps by
// optim.<stage>_steps.
bool sets_key(const std::vector<ConfigLine>& lines, const std::string& key) {
  if (has_key(lines, key)) return true;
  const std::string prefix = "optim.";
  if (key.compare(0, prefix.size(), prefix) != 0) return false;
  const std::size_t dot = key.find('.', prefix.size());
  if (dot == std::string::npos) return false;
  const std::string stage = key.substr(prefix.size(), dot - prefix.size());
  const std::string field = key.substr(dot + 1);
  if (field == "steps") return has_key(lines, prefix + stage + "_steps");
  return has_key(lines, prefix + field);
}

}  // namespace

namespace {

// Keys added after checkpoints were first written, whose default reproduces what a file written
// before them meant: such a file (every other key set, no base) still reads, e.g. a run's
// gpt.ckpt from before consistency pre-training existed.
// Keys added after configs were first written, each with what a text written before it
// existed meant by leaving it out (the behaviour of that time, whatever the bases say now).
struct AddedLater {
  const char* key;
  void (*set_meaning_before)(ModelConfig* config);
};
const AddedLater kAddedLater[] = {
    {"consistency.pretrain_steps", [](ModelConfig* c) { c->consistency.pretrain_steps = 0; }},
    {"consistency.finetune", [](ModelConfig* c) { c->consistency.finetune = true; }},
    {"text.align_all_parts", [](ModelConfig* c) { c->text.align_all_parts = false; }},
};

const AddedLater* added_later(const std::string& key) {
  for (const AddedLater& a : kAddedLater)
    if (key == a.key) return &a;
  return nullptr;
}

}  // namespace

Result<ModelConfig> config_from_text(std::string_view text) {
  // Pass 1: lines, syntax, repeated keys; pass 2 applies them to the base they choose.
  std::vector<ConfigLine> lines;
  int line_number = 0;
  while (!text.empty()) {
    const size_t newline = text.find('\n');
    std::string_view line = trim(text.substr(0, newline));
    text = newline == std::string_view::npos ? std::string_view() : text.substr(newline + 1);
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    const size_t equals = line.find('=');
    if (equals == std::string_view::npos) {
      return Status::error(StatusCode::kInvalidArgument, "config line %d: no '=' in '%.*s'",
                           line_number, static_cast<int>(line.size()), line.data());
    }
    ConfigLine entry{line_number, std::string(trim(line.substr(0, equals))),
                     std::string(trim(line.substr(equals + 1)))};
    for (const ConfigLine& earlier : lines) {
      if (earlier.key == entry.key) {
        return Status::error(StatusCode::kInvalidArgument,
                             "config line %d: key '%s' is given twice (first on line %d)",
                             line_number, entry.key.c_str(), earlier.number);
      }
    }
    lines.push_back(std::move(entry));
  }
  const ConfigLine* base_line = nullptr;
  const ConfigLine* name_line = nullptr;
  for (const ConfigLine& line : lines) {
    if (line.key == "base") base_line = &line;
    if (line.key == "name") name_line = &line;
  }
  // The written keys the text leaves out, those added later aside: none in a complete text.
  std::vector<std::string> missing;
  for (const std::string& key : written_keys()) {
    if (!sets_key(lines, key) && added_later(key) == nullptr) missing.push_back(key);
  }
  ModelConfig config = paper_config();
  if (base_line != nullptr) {
    if (!is_named_base(base_line->value)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "config line %d: key 'base' is '%s', not paper, small or humanml3d",
                           base_line->number, base_line->value.c_str());
    }
    config = named_config(base_line->value).value();
  } else if (name_line != nullptr && is_named_base(name_line->value)) {
    config = named_config(name_line->value).value();
  } else if (name_line != nullptr && !missing.empty()) {
    // A name of its own says nothing about the sizes: the text must say which base, or set
    // every key itself.
    return Status::error(StatusCode::kInvalidArgument,
                         "config line %d: key 'name' '%s' is no base: add "
                         "base=paper|small|humanml3d (or set all %zu unset keys, e.g. '%s')",
                         name_line->number, name_line->value.c_str(), missing.size(),
                         missing.front().c_str());
  }
  if (base_line == nullptr && missing.empty()) {
    // A complete text (as checkpoints store it) that lacks a key added later was written
    // before the key existed.
    for (const AddedLater& a : kAddedLater)
      if (!sets_key(lines, a.key)) a.set_meaning_before(&config);
  }
  if (base_line != nullptr && name_line == nullptr) config.name = base_line->value;
  for (const ConfigLine& line : lines) {
    if (&line == base_line) continue;
    FieldReader reader;
    reader.key = line.key;
    reader.value = line.value;
    visit_fields(config, reader);
    if (!reader.matched) visit_legacy_fields(config, reader);
    if (!reader.matched) {
      return Status::error(StatusCode::kInvalidArgument, "config line %d: unknown key '%s'",
                           line.number, line.key.c_str());
    }
    if (!reader.status.is_ok()) return reader.status.with_context("config line %d", line.number);
  }
  return config;
}

namespace {

Status check_non_negative(const std::string& key, int value) {
  if (value >= 0) return Status::success();
  return Status::error(StatusCode::kInvalidArgument, "config key '%s' must be >= 0, is %d",
                       key.c_str(), value);
}

// lo <= value < hi (or <= hi when `hi_included`).
Status check_range(const std::string& key, float value, float lo, float hi, bool hi_included) {
  if (value >= lo && (value < hi || (hi_included && value == hi))) return Status::success();
  return Status::error(StatusCode::kInvalidArgument, "config key '%s' is %g, outside [%g, %g%c",
                       key.c_str(), static_cast<double>(value), static_cast<double>(lo),
                       static_cast<double>(hi), hi_included ? ']' : ')');
}

Status check_float_positive(const std::string& key, float value) {
  if (value > 0.0f) return Status::success();
  return Status::error(StatusCode::kInvalidArgument, "config key '%s' must be > 0, is %g",
                       key.c_str(), static_cast<double>(value));
}

Status check_float_non_negative(const std::string& key, float value) {
  if (value >= 0.0f) return Status::success();
  return Status::error(StatusCode::kInvalidArgument, "config key '%s' must be >= 0, is %g",
                       key.c_str(), static_cast<double>(value));
}

Status validate_stage_optim(const std::string& p, const StageOptimConfig& s) {
  T2MX_RETURN_IF_ERROR(check_float_positive(p + "learning_rate", s.learning_rate));
  T2MX_RETURN_IF_ERROR(check_range(p + "beta1", s.beta1, 0.0f, 1.0f, false));
  T2MX_RETURN_IF_ERROR(check_range(p + "beta2", s.beta2, 0.0f, 1.0f, false));
  T2MX_RETURN_IF_ERROR(check_float_non_negative(p + "weight_decay", s.weight_decay));
  T2MX_RETURN_IF_ERROR(check_non_negative(p + "warmup_steps", s.warmup_steps));
  T2MX_RETURN_IF_ERROR(check_non_negative(p + "lr_step_every", s.lr_step_every));
  T2MX_RETURN_IF_ERROR(check_float_positive(p + "lr_step_gamma", s.lr_step_gamma));
  return check_positive((p + "steps").c_str(), s.steps);
}

}  // namespace

bool consistency_applies(const ModelConfig& config) {
  return config.consistency.enabled && (config.gpt.hand_branch || config.gpt.face_branch);
}

Status validate_config(const ModelConfig& c) {
  T2MX_RETURN_IF_ERROR(check_float_positive("fps", c.fps));
  const char* names[3] = {"body", "hand", "face"};
  const VqConfig* vqs[3] = {&c.body, &c.hand, &c.face};
  for (int i = 0; i < 3; ++i) {
    const VqConfig& v = *vqs[i];
    const std::string p = names[i];
    T2MX_RETURN_IF_ERROR(check_positive((p + ".input_dim").c_str(), v.input_dim));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".width").c_str(), v.width));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".code_dim").c_str(), v.code_dim));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".codebook_size").c_str(), v.codebook_size));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".depth").c_str(), v.depth));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".dilation_growth").c_str(), v.dilation_growth));
    T2MX_RETURN_IF_ERROR(check_non_negative(p + ".down_t", v.down_t));
    T2MX_RETURN_IF_ERROR(check_non_negative(p + ".causal_right_pad", v.causal_right_pad));
    if (v.down_t > 8) {
      return Status::error(StatusCode::kInvalidArgument,
                           "config key '%s.down_t' is %d: at most 8 (2^8 frames per token)",
                           names[i], v.down_t);
    }
    T2MX_RETURN_IF_ERROR(check_range(p + ".ema_decay", v.ema_decay, 0.0f, 1.0f, false));
    T2MX_RETURN_IF_ERROR(check_float_non_negative(p + ".commit_beta", v.commit_beta));
    T2MX_RETURN_IF_ERROR(check_float_non_negative(p + ".velocity_alpha", v.velocity_alpha));
    if (v.velocity_begin < 0 || v.velocity_end < v.velocity_begin || v.velocity_end > v.input_dim) {
      return Status::error(StatusCode::kInvalidArgument,
                           "config key '%s.velocity_begin/end' [%d, %d) outside [0, %d)", names[i],
                           v.velocity_begin, v.velocity_end, v.input_dim);
    }
  }
  T2MX_RETURN_IF_ERROR(check_positive("text.vocab_size", c.text.vocab_size));
  T2MX_RETURN_IF_ERROR(check_positive("text.context_length", c.text.context_length));
  T2MX_RETURN_IF_ERROR(check_positive("text.width", c.text.width));
  T2MX_RETURN_IF_ERROR(check_positive("text.heads", c.text.heads));
  T2MX_RETURN_IF_ERROR(check_positive("text.layers", c.text.layers));
  T2MX_RETURN_IF_ERROR(check_positive("text.output_dim", c.text.output_dim));
  if (c.text.width % c.text.heads != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'text.heads' (%d) must divide text.width (%d)", c.text.heads,
                         c.text.width);
  }
  const GptConfig& g = c.gpt;
  T2MX_RETURN_IF_ERROR(check_positive("gpt.embed_dim", g.embed_dim));
  T2MX_RETURN_IF_ERROR(check_positive("gpt.heads", g.heads));
  T2MX_RETURN_IF_ERROR(check_positive("gpt.base_layers", g.base_layers));
  T2MX_RETURN_IF_ERROR(check_positive("gpt.branch_layers", g.branch_layers));
  T2MX_RETURN_IF_ERROR(check_positive("gpt.ff_multiplier", g.ff_multiplier));
  if (g.block_size < 2) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'gpt.block_size' is %d: at least 2 (the condition and one "
                         "token)",
                         g.block_size);
  }
  if (g.embed_dim % g.heads != 0 || g.embed_dim % 2 != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'gpt.heads' (%d) must divide gpt.embed_dim (%d, even)",
                         g.heads, g.embed_dim);
  }
  if (g.codebook_size != c.body.codebook_size || g.code_dim != c.body.code_dim) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'gpt.codebook_size/code_dim' (%d x %d) must equal the body "
                         "codebook (%d x %d)",
                         g.codebook_size, g.code_dim, c.body.codebook_size, c.body.code_dim);
  }
  if (c.hand.codebook_size != g.codebook_size || c.face.codebook_size != g.codebook_size) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'hand/face.codebook_size' must equal gpt.codebook_size (%d): "
                         "every branch predicts K + 1 classes",
                         g.codebook_size);
  }
  if (g.condition_dim != c.text.output_dim) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'gpt.condition_dim' (%d) must equal text.output_dim (%d)",
                         g.condition_dim, c.text.output_dim);
  }
  T2MX_RETURN_IF_ERROR(check_range("gpt.dropout", g.dropout, 0.0f, 1.0f, false));
  T2MX_RETURN_IF_ERROR(check_range("gpt.pkeep", g.pkeep, 0.0f, 1.0f, true));
  T2MX_RETURN_IF_ERROR(check_float_non_negative("gpt.eta_hand", g.eta_hand));
  T2MX_RETURN_IF_ERROR(check_float_non_negative("gpt.eta_face", g.eta_face));
  const ConsistencyConfig& k = c.consistency;
  T2MX_RETURN_IF_ERROR(check_positive("consistency.hidden_dim", k.hidden_dim));
  T2MX_RETURN_IF_ERROR(check_positive("consistency.feature_dim", k.feature_dim));
  T2MX_RETURN_IF_ERROR(check_float_positive("consistency.temperature", k.temperature));
  T2MX_RETURN_IF_ERROR(
      check_float_non_negative("consistency.lambda_body_hand", k.lambda_body_hand));
  T2MX_RETURN_IF_ERROR(
      check_float_non_negative("consistency.lambda_body_face", k.lambda_body_face));
  T2MX_RETURN_IF_ERROR(
      check_float_non_negative("consistency.lambda_hand_face", k.lambda_hand_face));
  T2MX_RETURN_IF_ERROR(check_non_negative("consistency.pretrain_steps", k.pretrain_steps));
  if (!k.finetune && k.pretrain_steps == 0 && k.enabled) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'consistency.finetune' is 0 but 'consistency.pretrain_steps' "
                         "is 0: frozen extractors must be pre-trained first");
  }
  T2MX_RETURN_IF_ERROR(check_positive("optim.batch_size", c.optim.batch_size));
  T2MX_RETURN_IF_ERROR(check_positive("optim.window_frames", c.optim.window_frames));
  for (TrainingStageKind kind :
       {TrainingStageKind::kVq, TrainingStageKind::kText, TrainingStageKind::kGpt}) {
    T2MX_RETURN_IF_ERROR(validate_stage_optim(
        std::string("optim.") + training_stage_kind_name(kind) + ".", c.optim.stage(kind)));
  }
  return Status::success();
}

}  // namespace t2mx::models
