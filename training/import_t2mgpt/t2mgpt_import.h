// `t2mx-train import-t2mgpt`: T2M-GPT's released VQ-VAE ({'net': state_dict}) and GPT
// ({'trans': state_dict}) files, as PyTorch saved them, become our checkpoints: the body expert
// (263-dim HumanML3D input) and a single-branch GPT with a plain token embedding, under the
// `humanml3d` config with the dimensions read from the files' shapes (t2mgpt_mapping.h).
//
// Written into `out_dir` (created if missing):
//   vq_body.ckpt   stage "vq_body", module "vq_body" (training/train/checkpoint.h, step 0)
//   gpt.ckpt       stage "gpt", module "gpt"
//   body_mean.npy, body_std.npy   float32 (input_dim): T2M-GPT's Mean.npy / Std.npy, when given
// Both checkpoints carry the config and the notes "import_source" (the file) and
// "normalization" (the two .npy names, or "missing"). Without the statistics a model's output
// cannot be turned back into motion features, so the result carries a warning saying so.
//
// Ownership: plain values; models built here are owned by ImportedModels' module holders.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "training/import_t2mgpt/t2mgpt_mapping.h"

namespace t2mx::import_t2mgpt {

struct ImportedModels {
  models::ModelConfig config;  // humanml3d with the files' dimensions
  models::VqVae vq{nullptr};
  models::MultiIndexGpt gpt{nullptr};
};

// Reads both files and fills the models (no output written). Errors name the file and the key.
Result<ImportedModels> import_t2mgpt_models(const std::string& vq_path, const std::string& gpt_path,
                                            const ArchitectureHints& hints);

struct T2mGptImportRequest {
  std::string vq_path;
  std::string gpt_path;
  std::string mean_path;  // both or neither
  std::string std_path;
  std::string out_dir;
  ArchitectureHints hints;
};

struct T2mGptImportResult {
  models::ModelConfig config;
  std::vector<std::string> written;   // paths, in the order written
  std::vector<std::string> warnings;  // e.g. the missing normalisation statistics
  std::int64_t vq_values = 0;         // parameter + buffer elements imported
  std::int64_t gpt_values = 0;
};

// Imports and writes everything. Errors: those of import_t2mgpt_models; kInvalidArgument for
// only one of mean/std; kInvalidFile for statistics of the wrong size or a std that is not
// finite and positive (naming the file and index); kIoError for the output folder or files.
Result<T2mGptImportResult> import_t2mgpt(const T2mGptImportRequest& request);

}  // namespace t2mx::import_t2mgpt
