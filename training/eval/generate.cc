// Host-side text -> motion (generate.h).
#include "training/eval/generate.h"

#include <filesystem>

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

Result<GeneratedMotion> generate_motion(TrainedModels& models, text::ClipTokenizer& tokenizer,
                                        std::string_view caption,
                                        const GenerationOptions& options) {
  text::ClipContext context;
  T2MX_RETURN_IF_ERROR(tokenizer.encode_context(caption, &context));
  GeneratedMotion out;
  try {
    torch::NoGradGuard no_grad;
    const torch::Tensor feature = models.text->encode_text(models::clip_batch({context}).ids);
    const int max_tokens =
        options.max_tokens > 0 ? options.max_tokens : models.config.gpt.block_size - 1;
    models::GptLogits last;  // kept alive until the next step (BranchLogits points into it)
    torch::Tensor body_row, hand_row, face_row;
    StepLogitsFn step = [&](const std::vector<std::int64_t>& tokens) {
      const torch::Tensor input =
          torch::tensor(tokens, torch::kLong).reshape({1, static_cast<long>(tokens.size())});
      last = models.gpt->forward(feature, input);
      BranchLogits l;
      body_row = last.body[0][-1].to(torch::kFloat).contiguous();
      l.body = body_row.data_ptr<float>();
      l.count = static_cast<int>(body_row.numel());
      if (last.hand.defined()) {
        hand_row = last.hand[0][-1].to(torch::kFloat).contiguous();
        l.hand = hand_row.data_ptr<float>();
      }
      if (last.face.defined()) {
        face_row = last.face[0][-1].to(torch::kFloat).contiguous();
        l.face = face_row.data_ptr<float>();
      }
      return l;
    };
    OwnedTokenSampler sampler(options.sampling, options.seed,
                              models.gpt->config().codebook_size + 1);
    const TokenSequences tokens = sample_token_sequences(step, max_tokens, sampler.get());
    out.body_tokens = tokens.body;
    out.hand_tokens = tokens.hand;
    out.face_tokens = tokens.face;
    const std::vector<std::int64_t>* lists[3] = {&out.body_tokens, &out.hand_tokens,
                                                 &out.face_tokens};
    std::vector<float>* features[3] = {&out.body, &out.hand, &out.face};
    for (int i = 0; i < 3; ++i) {
      if (models.vq[i].is_empty() || lists[i]->empty()) continue;
      const torch::Tensor codes =
          torch::tensor(*lists[i], torch::kLong).reshape({1, static_cast<long>(lists[i]->size())});
      const torch::Tensor decoded = models.norm[i]->denormalize(models.vq[i]->decode(codes)[0]);
      out.num_frames = static_cast<int>(decoded.size(0));
      *features[i] = tensor_values(decoded);
    }
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "generating '%.*s': %s",
                         static_cast<int>(caption.size()), caption.data(), e.what());
  }
  return out;
}

}  // namespace t2mx::eval
