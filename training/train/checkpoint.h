// Training checkpoints: one LibTorch archive (torch::serialize::OutputArchive, a zip file that
// InputArchive::load_from reads) per save, holding everything needed to continue a run exactly:
// the modules' parameters and buffers (the quantizers' EMA codebook state lives in buffers), the
// optimizers' state, the step, the seed, the model config as text (models::config_to_text), the
// torch CPU generator's state and every std::mt19937_64 of the data path, plus free-form notes.
//
// Archive layout (format version 1), every key at the top level:
//   "t2mx_checkpoint"   int      format version (1)
//   "stage"             string   what trained, e.g. "vq_body", "vq_hand", "vq_face", "text", "gpt"
//   "step"              int      optimizer steps done
//   "seed"              int      the run's seed
//   "config"            string   models::config_to_text of the run's config
//   "module_<name>"     archive  Module::save: parameters and buffers by their dotted names
//   "optimizer_<name>"  archive  Optimizer::save
//   "rng_torch_cpu"     tensor   at::detail::getDefaultCPUGenerator().get_state() (uint8)
//   "rng_<name>"        string   a std::mt19937_64 written with operator<<
//   "note_<name>"       string   anything else (e.g. a batch sampler's state)
// Names are [a-z0-9_] (LibTorch archives reject dots). Modules the converter reads are named
// "vq_body", "vq_hand", "vq_face" (models' VQ-VAE experts), "text" (the text encoder), "gpt".
// An importer of foreign weights (e.g. T2M-GPT) writes this format with save_checkpoint and
// empty optimizer and generator lists.
//
// Saving is atomic: the archive is serialised in memory, written to "<path>.tmp", fsync'ed,
// renamed onto `path`, and the folder is fsync'ed, so `path` is either the old checkpoint or
// the complete new one, never a torn file.
//
// Ownership: CheckpointParts borrows every module, optimizer and generator; they must outlive
// the call. Loading restores into those objects in place (shapes must match).
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "runtime/core/result.h"

namespace torch {
namespace nn {
class Module;
}  // namespace nn
namespace optim {
class Optimizer;
}  // namespace optim
}  // namespace torch

namespace t2mx::train {

inline constexpr std::int64_t kCheckpointFormatVersion = 1;

// The small, plain part of a checkpoint.
struct CheckpointMeta {
  std::string stage;
  std::int64_t step = 0;
  std::uint64_t seed = 0;
  std::string config_text;
  std::map<std::string, std::string> notes;
};

// The objects a checkpoint saves from and restores into (all borrowed).
struct CheckpointParts {
  std::vector<std::pair<std::string, torch::nn::Module*>> modules;
  std::vector<std::pair<std::string, torch::optim::Optimizer*>> optimizers;
  std::vector<std::pair<std::string, std::mt19937_64*>> generators;
  // true: also save / restore the global torch CPU generator ("rng_torch_cpu").
  bool torch_cpu_generator = true;
};

// Writes a checkpoint atomically. Errors: kInvalidArgument for a bad name (naming it),
// kIoError naming the temp file or the rename that failed; `path` is then untouched.
Status save_checkpoint(const std::string& path, const CheckpointMeta& meta,
                       const CheckpointParts& parts);

// Reads `path`, checks the format version and, when `expected_stage` is non-empty, the stage,
// then restores every part listed in `parts` (each must be present in the file; a module's
// parameters and buffers must match by name and shape). Errors: kNotFound / kIoError for the
// file, kInvalidFile naming the missing or mismatched entry, kUnsupportedVersion. On error the
// parts may be partly restored.
Result<CheckpointMeta> load_checkpoint(const std::string& path, const CheckpointParts& parts,
                                       const std::string& expected_stage = "");

// Reads only the meta fields (no parts restored), e.g. to print what a checkpoint holds.
Result<CheckpointMeta> read_checkpoint_meta(const std::string& path);

}  // namespace t2mx::train
