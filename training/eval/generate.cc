// Host-side text -> motion (generate.h).
#include "training/eval/generate.h"

#include <filesystem>
#include <memory>

#include "training/eval/tensor_values.h"
#include "training/eval/token_sequence.h"
#include "training/train/checkpoint.h"

namespace t2mx::eval {
namespace {

constexpr models::Modality kModalities[3] = {models::Modality::kBody, models::Modality::kHand,
                                             models::Modality::kFace};

bool branch_enabled(const models::GptConfig& gpt, models::Modality m) {
  if (m == models::Modality::kHand) return gpt.hand_branch;
  if (m == models::Modality::kFace) return gpt.face_branch;
  return true;
}

}  // namespace

Result<TrainedModels> load_trained_models(const std::string& run_dir, const int feature_dims[3]) {
  const std::string gpt_path = run_dir + "/gpt.ckpt";
  if (!std::filesystem::exists(gpt_path)) {
    return Status::error(StatusCode::kNotFound, "%s is missing: train the GPT first (--run)",
                         gpt_path.c_str());
  }
  T2MX_ASSIGN_OR_RETURN(const train::CheckpointMeta meta, train::read_checkpoint_meta(gpt_path));
  T2MX_ASSIGN_OR_RETURN(models::ModelConfig config, models::config_from_text(meta.config_text));
  TrainedModels m;
  m.config = config;
  try {
    m.text = models::ClipTextEncoder(config.text);
    m.gpt = models::MultiIndexGpt(config.gpt);
    train::CheckpointParts parts;
    parts.torch_cpu_generator = false;
    parts.modules = {{"gpt", m.gpt.ptr().get()}, {"text", m.text.ptr().get()}};
    T2MX_RETURN_IF_ERROR(train::load_checkpoint(gpt_path, parts, "gpt").status());
    m.text->eval();
    m.gpt->eval();
    for (int i = 0; i < 3; ++i) {
      const models::Modality modality = kModalities[i];
      if (!branch_enabled(config.gpt, modality)) continue;
      const std::string name = models::modality_name(modality);
      const std::string path = run_dir + "/vq_" + name + ".ckpt";
      m.vq[i] = models::VqVae(config.vq(modality));
      m.norm[i] = train::FeatureNormalizer(feature_dims[i]);
      train::CheckpointParts vq_parts;
      vq_parts.torch_cpu_generator = false;
      vq_parts.modules = {{"vq_" + name, m.vq[i].ptr().get()},
                          {"norm_" + name, m.norm[i].ptr().get()}};
      T2MX_RETURN_IF_ERROR(train::load_checkpoint(path, vq_parts, "vq_" + name).status());
      m.vq[i]->eval();
    }
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "loading %s: %s", run_dir.c_str(), e.what());
  }
  return m;
}

namespace {

// The last position's logits of one branch for every sequence of the batch, as floats
// (undefined: no branch).
torch::Tensor last_logits(const torch::Tensor& branch) {
  if (!branch.defined()) return {};
  return branch.select(1, -1).to(torch::kFloat).contiguous();
}

// The tokens of one motion through each expert's decoder, de-normalised.
void decode_motion(TrainedModels& models, const TokenSequences& tokens, GeneratedMotion* out) {
  out->body_tokens = tokens.body;
  out->hand_tokens = tokens.hand;
  out->face_tokens = tokens.face;
  const std::vector<std::int64_t>* lists[3] = {&out->body_tokens, &out->hand_tokens,
                                               &out->face_tokens};
  std::vector<float>* features[3] = {&out->body, &out->hand, &out->face};
  for (int i = 0; i < 3; ++i) {
    if (models.vq[i].is_empty() || lists[i]->empty()) continue;
    const torch::Tensor codes =
        torch::tensor(*lists[i], torch::kLong).reshape({1, static_cast<long>(lists[i]->size())});
    const torch::Tensor decoded = models.norm[i]->denormalize(models.vq[i]->decode(codes)[0]);
    out->num_frames = static_cast<int>(decoded.size(0));
    *features[i] = tensor_values(decoded);
  }
}

}  // namespace

Result<GeneratedMotion> generate_motion(TrainedModels& models, text::ClipTokenizer& tokenizer,
                                        std::string_view caption,
                                        const GenerationOptions& options) {
  T2MX_ASSIGN_OR_RETURN(std::vector<GeneratedMotion> motions,
                        generate_motions(models, tokenizer, {caption}, {options}));
  return std::move(motions.front());
}

Result<std::vector<GeneratedMotion>> generate_motions(
    TrainedModels& models, text::ClipTokenizer& tokenizer,
    const std::vector<std::string_view>& captions, const std::vector<GenerationOptions>& options) {
  if (captions.size() != options.size() || captions.empty()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "generate_motions: %zu captions and %zu options (equal, at least one)",
                         captions.size(), options.size());
  }
  const std::size_t n = captions.size();
  std::vector<text::ClipContext> contexts(n);
  for (std::size_t i = 0; i < n; ++i)
    T2MX_RETURN_IF_ERROR(tokenizer.encode_context(captions[i], &contexts[i]));
  std::vector<GeneratedMotion> out(n);
  std::size_t at = 0;  // the caption the error names
  try {
    torch::NoGradGuard no_grad;
    const torch::Tensor features = models.text->encode_text(models::clip_batch(contexts).ids);
    const int count = models.gpt->config().codebook_size + 1;
    std::vector<std::unique_ptr<OwnedTokenSampler>> samplers;
    std::vector<int> max_tokens;
    std::vector<TokenSequences> sequences(n);
    std::vector<std::int64_t> active;
    for (std::size_t i = 0; i < n; ++i) {
      samplers.push_back(
          std::make_unique<OwnedTokenSampler>(options[i].sampling, options[i].seed, count));
      max_tokens.push_back(options[i].max_tokens > 0 ? options[i].max_tokens
                                                     : models.config.gpt.block_size - 1);
      if (!token_sequence_done(sequences[i], max_tokens[i]))
        active.push_back(static_cast<std::int64_t>(i));
    }
    // Every unfinished sequence has as many tokens as the others (one a step, from none), so a
    // step is one forward over them all.
    while (!active.empty()) {
      const std::size_t length = sequences[static_cast<std::size_t>(active[0])].body.size();
      std::vector<std::int64_t> flat;
      for (const std::int64_t i : active) {
        const std::vector<std::int64_t>& body = sequences[static_cast<std::size_t>(i)].body;
        flat.insert(flat.end(), body.begin(), body.end());
      }
      const torch::Tensor input =
          torch::tensor(flat, torch::kLong)
              .reshape({static_cast<long>(active.size()), static_cast<long>(length)});
      const models::GptLogits logits =
          models.gpt->forward(features.index_select(0, torch::tensor(active)), input);
      const torch::Tensor body = last_logits(logits.body);
      const torch::Tensor hand = last_logits(logits.hand);
      const torch::Tensor face = last_logits(logits.face);
      std::vector<std::int64_t> still;
      for (std::size_t a = 0; a < active.size(); ++a) {
        const std::size_t i = static_cast<std::size_t>(active[a]);
        BranchLogits l;
        l.count = static_cast<int>(body.size(1));
        l.body = body[static_cast<long>(a)].data_ptr<float>();
        if (hand.defined()) l.hand = hand[static_cast<long>(a)].data_ptr<float>();
        if (face.defined()) l.face = face[static_cast<long>(a)].data_ptr<float>();
        append_token_step(l, samplers[i]->get(), &sequences[i]);
        if (!token_sequence_done(sequences[i], max_tokens[i]))
          still.push_back(static_cast<std::int64_t>(i));
      }
      active = std::move(still);
    }
    for (at = 0; at < n; ++at) decode_motion(models, sequences[at], &out[at]);
  } catch (const std::exception& e) {
    const std::string_view caption = captions[at < n ? at : 0];
    return Status::error(StatusCode::kInternal, "generating '%.*s'%s: %s",
                         static_cast<int>(caption.size()), caption.data(),
                         n > 1 ? " (in a batch)" : "", e.what());
  }
  return out;
}

}  // namespace t2mx::eval
