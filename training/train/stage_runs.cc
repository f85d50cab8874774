// The training subcommands' work, in-process (see stage_runs.h).
#include "training/train/stage_runs.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <torch/torch.h>

#include "platform/memory_info.h"
#include "training/data/packed/packed_dataset.h"
#include "training/models/memory_estimate.h"
#include "training/train/cpu_threads.h"
#include "training/train/global_batch.h"
#include "training/train/gpt_stage.h"
#include "training/train/process_group.h"
#include "training/train/stage_data.h"
#include "training/train/text_stage.h"
#include "training/train/torch_errors.h"
#include "training/train/trainer.h"
#include "training/train/vq_stage.h"

namespace t2mx::train {
namespace {

// The stage's own optimiser settings (optim.vq / optim.text / optim.gpt).
TrainerOptions trainer_options(const StageRunOptions& run, const models::ModelConfig& config,
                               models::TrainingStageKind kind) {
  const models::StageOptimConfig& optim = config.optim.stage(kind);
  TrainerOptions options;
  options.out_dir = run.out;
  options.steps = run.steps > 0 ? run.steps : optim.steps;
  options.seed = run.seed;
  options.config_text = models::config_to_text(config);
  options.learning_rate = optim.learning_rate;
  options.beta1 = optim.beta1;
  options.beta2 = optim.beta2;
  options.weight_decay = optim.weight_decay;
  options.warmup_steps = optim.warmup_steps;
  options.lr_step_every = optim.lr_step_every;
  options.lr_step_gamma = optim.lr_step_gamma;
  const std::int64_t tenth = std::max<std::int64_t>(1, options.steps / 10);
  options.validate_every = run.validate_every > 0 ? run.validate_every : tenth;
  options.checkpoint_every = run.checkpoint_every > 0 ? run.checkpoint_every : tenth;
  options.resume = run.resume;
  options.progress = run.progress;
  options.optimizer = run.optimizer;
  return options;
}

// Seeds torch and fixes the thread count before any module is built.
void prepare_torch(const StageRunOptions& run) {
  configure_cpu_threads(run.threads);
  torch::manual_seed(run.seed);
}

}  // namespace

Status stage_outcome(const Result<TrainingOutcome>& outcome, const std::string& stage,
                     const StageRunOptions& run) {
  if (!outcome.ok()) return outcome.status();
  const std::string checkpoint = checkpoint_path(run.out, stage);
  if (outcome->interrupted) {
    // Not a success: `all` must not go on to the next stage, nor a script to its next step.
    return Status::error(StatusCode::kFailedPrecondition,
                         "%s stopped by a signal at step %lld; %s is written: run the same "
                         "command with --resume to go on",
                         stage.c_str(), static_cast<long long>(outcome->final_step),
                         checkpoint.c_str());
  }
  double last_train = 0.0;
  for (const LogRow& row : outcome->rows) {
    if (row.phase == "train") last_train = row.values.front();
  }
  std::fprintf(stderr, "%s: step %lld, loss %.6g; %s\n", stage.c_str(),
               static_cast<long long>(outcome->final_step), last_train, checkpoint.c_str());
  if (outcome->world_size > 1) {
    const std::int64_t steps = std::max<std::int64_t>(
        1, outcome->final_step - (outcome->rows.empty() ? 0 : outcome->rows.front().step));
    std::fprintf(stderr, "%s: rank %d of %d, %.3f s in collectives (%.2f ms per step)\n",
                 stage.c_str(), run.parallel.rank, outcome->world_size,
                 outcome->communication_seconds,
                 1e3 * outcome->communication_seconds / static_cast<double>(steps));
  }
  return Status::success();
}

namespace {

// Stage creation builds LibTorch modules, which report errors by exception: keep them a Status
// (the message without LibTorch's C++ stack).
template <typename Make>
auto create_stage(Make make) -> decltype(make()) {
  try {
    return make();
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "building the stage: %.200s",
                         torch_error_message(e).c_str());
  }
}

// Refuses, before anything is built, a step that cannot fit in this machine's memory (CPU runs:
// a CUDA run's batch lives in device memory, which this does not measure).
Status check_memory(const StageRunOptions& run, const models::ModelConfig& config,
                    models::TrainingStageKind stage) {
  if (run.device != "cpu") return Status::success();
  const Status fits =
      models::check_step_fits_memory(config, stage, platform::available_memory_bytes());
  if (fits.is_ok()) return fits;
  return fits.with_context("--config %s", run.config.c_str());
}

// The GPU a rank trains on with --device cuda: its index on its machine (--local-rank,
// torchrun's LOCAL_RANK; else its rank) modulo the machine's GPUs, so that the ranks of one
// machine do not share a GPU while it has enough (NCCL refuses two ranks on one).
int rank_cuda_device(const ProcessGroupOptions& parallel) {
  const int local = parallel.local_rank >= 0 ? parallel.local_rank : parallel.rank;
  const int count = static_cast<int>(torch::cuda::device_count());
  return count > 0 ? local % count : 0;
}

struct Prepared {
  models::ModelConfig config;
  std::unique_ptr<data::PackedDataset> dataset;
  torch::Device device = torch::kCPU;
};

Result<Prepared> prepare(const StageRunOptions& run, models::TrainingStageKind stage) {
  T2MX_RETURN_IF_ERROR(check_device(run.device));
  Prepared prepared;
  T2MX_ASSIGN_OR_RETURN(prepared.config, resolve_config(run.config));
  T2MX_RETURN_IF_ERROR(check_memory(run, prepared.config, stage));
  Result<data::PackedDataset> dataset = data::PackedDataset::open(run.data);
  if (!dataset.ok()) return dataset.status().with_context("--data %s", run.data.c_str());
  prepared.dataset = std::make_unique<data::PackedDataset>(std::move(dataset).value());
  prepared.device =
      run.device == "cuda"
          ? torch::Device(torch::kCUDA,
                          static_cast<c10::DeviceIndex>(rank_cuda_device(run.parallel)))
          : torch::Device(torch::kCPU);
  prepare_torch(run);
  return prepared;
}

bool same_bytes(const std::string& a, const std::string& b) {
  std::ifstream x(a, std::ios::binary), y(b, std::ios::binary);
  return x && y &&
         std::string(std::istreambuf_iterator<char>(x), {}) ==
             std::string(std::istreambuf_iterator<char>(y), {});
}

// --experts-from: the base run's experts and text encoder, copied into `out` (so the run folder
// stays complete for eval and convert). A file already in `out` must be the same bytes.
Status copy_experts(const std::string& from, const std::string& out) {
  if (!std::filesystem::exists(from + "/vq_body.ckpt")) {
    return Status::error(StatusCode::kNotFound, "--experts-from %s: no vq_body.ckpt there",
                         from.c_str());
  }
  std::error_code error;
  std::filesystem::create_directories(out, error);
  for (const char* stage : {"vq_body", "vq_hand", "vq_face", "text"}) {
    for (const char* suffix : {".ckpt", "_config.txt"}) {
      const std::string name = std::string(stage) + suffix;
      const std::string source = from + "/" + name, target = out + "/" + name;
      if (!std::filesystem::exists(source)) continue;
      if (std::filesystem::exists(target)) {
        if (same_bytes(source, target)) continue;
        return Status::error(StatusCode::kInvalidArgument,
                             "%s differs from %s: a run reusing experts must not have its own "
                             "(use a fresh --out)",
                             target.c_str(), source.c_str());
      }
      if (!std::filesystem::copy_file(source, target, error)) {
        return Status::error(StatusCode::kIoError, "copying %s to %s: %s", source.c_str(),
                             target.c_str(), error.message().c_str());
      }
    }
  }
  return Status::success();
}

}  // namespace

Result<models::ModelConfig> resolve_config(const std::string& name_or_path) {
  if (name_or_path == "paper" || name_or_path == "small" || name_or_path == "humanml3d") {
    T2MX_ASSIGN_OR_RETURN(models::ModelConfig config, models::named_config(name_or_path));
    T2MX_RETURN_IF_ERROR(models::validate_config(config));
    return config;
  }
  std::ifstream in(name_or_path);
  if (!in) {
    return Status::error(StatusCode::kInvalidArgument,
                         "--config '%s' is neither paper, small, humanml3d nor a readable file",
                         name_or_path.c_str());
  }
  std::stringstream text;
  text << in.rdbuf();
  Result<models::ModelConfig> config = models::config_from_text(text.str());
  if (!config.ok()) return config.status().with_context("--config %s", name_or_path.c_str());
  const Status valid = models::validate_config(*config);
  if (!valid.is_ok()) return valid.with_context("--config %s", name_or_path.c_str());
  return config;
}

Status check_device(const std::string& device) {
  if (device == "cpu") return Status::success();
  if (device == "cuda") {
    if (torch::cuda::is_available()) return Status::success();
    return Status::error(StatusCode::kInvalidArgument,
                         "--device cuda: this LibTorch has no usable CUDA device "
                         "(torch::cuda::is_available() is false); use --device cpu");
  }
  return Status::error(StatusCode::kInvalidArgument, "--device '%s' is not cpu or cuda",
                       device.c_str());
}

namespace {

// What every stage's options share: the prepared data and config, the seed, the device and this
// rank's place in `group`.
template <typename StageOptions>
StageOptions shared_stage_options(const Prepared& prepared, const StageRunOptions& run,
                                  ProcessGroup& group) {
  StageOptions options;
  options.dataset = prepared.dataset.get();
  options.config = prepared.config;
  options.seed = run.seed;
  options.device = prepared.device;
  options.rank = group.rank();
  options.world_size = group.world_size();
  options.collective = &group;
  return options;
}

// Each stage trains with `group`'s ranks (one process: a world of one).
Status train_vq(const StageRunOptions& run, models::Modality modality, ProcessGroup& group) {
  T2MX_ASSIGN_OR_RETURN(Prepared prepared, prepare(run, models::TrainingStageKind::kVq));
  VqStageOptions options = shared_stage_options<VqStageOptions>(prepared, run, group);
  options.modality = modality;
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<VqStage> stage,
                        create_stage([&] { return VqStage::create(options); }));
  TrainerOptions trainer = trainer_options(run, prepared.config, models::TrainingStageKind::kVq);
  trainer.group = &group;
  return stage_outcome(run_training(*stage, trainer), stage->name(), run);
}

Status train_text(const StageRunOptions& run, ProcessGroup& group) {
  T2MX_ASSIGN_OR_RETURN(Prepared prepared, prepare(run, models::TrainingStageKind::kText));
  TextStageOptions options = shared_stage_options<TextStageOptions>(prepared, run, group);
  options.run_dir = run.out;
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<TextStage> stage,
                        create_stage([&] { return TextStage::create(options); }));
  TrainerOptions trainer = trainer_options(run, prepared.config, models::TrainingStageKind::kText);
  trainer.group = &group;
  return stage_outcome(run_training(*stage, trainer), "text", run);
}

Status train_gpt(const StageRunOptions& run, ProcessGroup& group) {
  if (!run.experts_from.empty()) {
    // Rank 0 copies first, so that ranks sharing RUN_DIR find complete files (their copy then
    // checks the bytes); a rank with a RUN_DIR of its own copies its own.
    if (group.leader()) T2MX_RETURN_IF_ERROR(copy_experts(run.experts_from, run.out));
    T2MX_RETURN_IF_ERROR(group.barrier("waiting for rank 0's copy of --experts-from"));
    if (!group.leader()) T2MX_RETURN_IF_ERROR(copy_experts(run.experts_from, run.out));
  }
  T2MX_ASSIGN_OR_RETURN(Prepared prepared, prepare(run, models::TrainingStageKind::kGpt));
  // Reused experts and text encoder stay as they are, so runs that share them differ in the
  // GPT alone.
  if (!run.experts_from.empty()) prepared.config.text.trainable = false;
  GptStageOptions options = shared_stage_options<GptStageOptions>(prepared, run, group);
  options.run_dir = run.out;
  options.clip = run.clip;
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<GptStage> stage,
                        create_stage([&] { return GptStage::create(options); }));
  if (stage->long_train_motions() > 0 && group.leader()) {
    std::fprintf(stderr,
                 "gpt: %zu of %zu train motions have more than gpt.block_size - 1 = %d tokens: "
                 "they train on their first %d tokens, without END\n",
                 stage->long_train_motions(), stage->train_motions(),
                 prepared.config.gpt.block_size - 1, prepared.config.gpt.block_size - 1);
  }
  TrainerOptions trainer = trainer_options(run, prepared.config, models::TrainingStageKind::kGpt);
  trainer.group = &group;
  return stage_outcome(run_training(*stage, trainer), "gpt", run);
}

// One group for the whole command (`all` keeps it across its stages: a store is not reused).
// A batch the ranks cannot share equally is refused before waiting for them.
// (ProcessGroup::connect checks the rendezvous options.)
Result<std::unique_ptr<ProcessGroup>> join(const StageRunOptions& run) {
  T2MX_ASSIGN_OR_RETURN(const models::ModelConfig config, resolve_config(run.config));
  const Status split =
      check_batch_split(config.optim.batch_size, run.parallel.world_size, /*have_collective=*/true);
  if (!split.is_ok()) return split.with_context("--config %s", run.config.c_str());
  T2MX_RETURN_IF_ERROR(check_device(run.device));
  ProcessGroupOptions parallel = run.parallel;
  if (run.device == "cuda") parallel.cuda_device = rank_cuda_device(parallel);
  return ProcessGroup::connect(parallel);
}

}  // namespace

Status run_vq(const StageRunOptions& run, models::Modality modality) {
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<ProcessGroup> group, join(run));
  return train_vq(run, modality, *group);
}

Status run_text(const StageRunOptions& run) {
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<ProcessGroup> group, join(run));
  return train_text(run, *group);
}

Status run_gpt(const StageRunOptions& run) {
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<ProcessGroup> group, join(run));
  return train_gpt(run, *group);
}

Status run_all(const StageRunOptions& run) {
  T2MX_ASSIGN_OR_RETURN(Prepared prepared, prepare(run, models::TrainingStageKind::kVq));
  // Every stage's batch is checked before the first one trains for half an hour.
  for (models::TrainingStageKind stage :
       {models::TrainingStageKind::kText, models::TrainingStageKind::kGpt}) {
    if (stage == models::TrainingStageKind::kText && !prepared.config.text.trainable) continue;
    T2MX_RETURN_IF_ERROR(check_memory(run, prepared.config, stage));
  }
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<ProcessGroup> group, join(run));
  for (models::Modality modality :
       {models::Modality::kBody, models::Modality::kHand, models::Modality::kFace}) {
    const bool wanted = modality == models::Modality::kBody ||
                        (modality == models::Modality::kHand && prepared.config.gpt.hand_branch) ||
                        (modality == models::Modality::kFace && prepared.config.gpt.face_branch);
    if (!wanted) continue;
    const Status status = train_vq(run, modality, *group);
    if (!status.is_ok()) return status.with_context("vq %s", models::modality_name(modality));
  }
  if (prepared.config.text.trainable) {
    const Status status = train_text(run, *group);
    if (!status.is_ok()) return status.with_context("text");
  } else {
    std::fprintf(stderr, "text: frozen CLIP encoder in this config, stage skipped\n");
  }
  const Status status = train_gpt(run, *group);
  if (!status.is_ok()) return status.with_context("gpt");
  return Status::success();
}

}  // namespace t2mx::train
