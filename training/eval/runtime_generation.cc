// The device runtime's motions as the evaluator reads them (runtime_generation.h).
#include "training/eval/runtime_generation.h"

#include <optional>
#include <vector>

#include "platform/file_digest.h"
#include "runtime/model/model.h"
#include "runtime/motion/feature_encoder.h"
#include "runtime/session/motion_session.h"

namespace t2mx::eval {

struct RuntimeGenerator::State {
  std::optional<model::Model> file;
  std::unique_ptr<session::MotionModel> motion;  // points into `file`
  std::optional<session::MotionSession> session;
  std::vector<motion::SmplxFrame> buffer, frames;
};

namespace {

// The hash the file's provenance records of the GPT checkpoint it was converted from.
std::string gpt_source_hash(const model::Model& file) {
  const auto* sources = file.file().provenance()->sources();
  if (sources == nullptr) return "";
  for (const auto* source : *sources) {
    if (source->role() != nullptr && source->role()->str() == "gpt" && source->sha256() != nullptr)
      return source->sha256()->str();
  }
  return "";
}

}  // namespace

RuntimeGenerator::RuntimeGenerator(std::unique_ptr<State> state) : state_(std::move(state)) {}
RuntimeGenerator::RuntimeGenerator(RuntimeGenerator&&) noexcept = default;
RuntimeGenerator& RuntimeGenerator::operator=(RuntimeGenerator&&) noexcept = default;
RuntimeGenerator::~RuntimeGenerator() = default;

Result<RuntimeGenerator> RuntimeGenerator::open(const std::string& model_path,
                                                const std::string& run_dir) {
  auto state = std::make_unique<State>();
  Result<model::Model> file = model::Model::load(model_path.c_str());
  if (!file.ok()) return file.status().with_context("%s", model_path.c_str());
  state->file.emplace(std::move(file).value());
  if (!run_dir.empty()) {
    const std::string checkpoint = run_dir + "/gpt.ckpt";
    T2MX_ASSIGN_OR_RETURN(const std::string run_hash, platform::sha256_of_file(checkpoint));
    const std::string file_hash = gpt_source_hash(*state->file);
    if (file_hash != run_hash) {
      return Status::error(StatusCode::kFailedPrecondition,
                           "not converted from this run: its gpt source is %s, the run's %.12s "
                           "(convert the run with t2mx-convert model); %s, %s",
                           file_hash.empty() ? "not recorded" : file_hash.substr(0, 12).c_str(),
                           run_hash.c_str(), model_path.c_str(), checkpoint.c_str());
    }
  }
  Result<std::unique_ptr<session::MotionModel>> prepared =
      session::MotionModel::prepare(*state->file);
  if (!prepared.ok()) return prepared.status().with_context("%s", model_path.c_str());
  state->motion = std::move(prepared).value();
  if (!state->motion->has_skeleton()) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "%s records no canonical skeleton: the evaluator encodes the frames on "
                         "it (convert the run with its data's rig)",
                         model_path.c_str());
  }
  Result<session::MotionSession> created = session::MotionSession::create(*state->motion, nullptr);
  if (!created.ok()) return created.status().with_context("%s", model_path.c_str());
  state->session.emplace(std::move(created).value());
  state->buffer.resize(static_cast<std::size_t>(state->session->queue_capacity()));
  return RuntimeGenerator(std::move(state));
}

bool RuntimeGenerator::makes(int part) const {
  return state_->motion->decoder(static_cast<session::Part>(part)) != nullptr;
}

Result<GeneratedMotion> RuntimeGenerator::generate(std::string_view caption,
                                                   const GenerationOptions& options) {
  session::SessionOptions o;
  o.sampling = options.sampling;
  o.seed = options.seed;
  if (options.max_tokens > 0) o.sampling.max_tokens = options.max_tokens;
  session::MotionSession& s = *state_->session;
  T2MX_RETURN_IF_ERROR(s.begin(caption, o));
  GeneratedMotion out;
  std::vector<motion::SmplxFrame>& frames = state_->frames;
  frames.clear();
  for (;;) {
    session::StepResult step;
    T2MX_RETURN_IF_ERROR(s.step(&step));
    if (!step.motion_ended) {
      out.body_tokens.push_back(step.tokens.body);
      if (step.tokens.hand >= 0) out.hand_tokens.push_back(step.tokens.hand);
      if (step.tokens.face >= 0) out.face_tokens.push_back(step.tokens.face);
    }
    const int n = s.take_frames(state_->buffer.data(), static_cast<int>(state_->buffer.size()));
    frames.insert(frames.end(), state_->buffer.begin(), state_->buffer.begin() + n);
    if (step.motion_ended) break;
  }
  out.num_frames = motion::feature_frame_count(static_cast<int>(frames.size()));
  if (out.num_frames < 1) {
    return Status::error(StatusCode::kInternal, "'%.*s': the runtime made %zu frames",
                         static_cast<int>(caption.size()), caption.data(), frames.size());
  }
  const std::size_t rows = static_cast<std::size_t>(out.num_frames);
  out.body.resize(rows * motion::kBodyFeatureDim);
  if (makes(1)) out.hand.resize(rows * motion::kHandFeatureDim);
  if (makes(2)) out.face.resize(rows * motion::kFaceFeatureDim);
  motion::SmplxSequenceView view;
  view.frames = frames.data();
  view.num_frames = static_cast<int>(frames.size());
  view.fps = static_cast<float>(state_->motion->fps());
  T2MX_RETURN_IF_ERROR(motion::encode_features(
      view, state_->motion->skeleton(), {}, out.body.data(),
      out.hand.empty() ? nullptr : out.hand.data(), out.face.empty() ? nullptr : out.face.data()));
  return out;
}

}  // namespace t2mx::eval
