// The import-t2mgpt pipeline: read both state dicts, build the humanml3d models from their
// shapes, copy the weights, write checkpoints and the normalisation statistics.
#include "training/import_t2mgpt/t2mgpt_import.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "runtime/export/npy.h"
#include "training/train/checkpoint.h"

namespace t2mx::import_t2mgpt {
namespace {

std::int64_t element_count(torch::nn::Module& module) {
  std::int64_t n = 0;
  for (const auto& p : module.named_parameters(true)) n += p.value().numel();
  for (const auto& b : module.named_buffers(true)) n += b.value().numel();
  return n;
}

Status make_folder(const std::string& path) {
  std::string partial;
  for (std::size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || (path[i] == '/' && i > 0)) {
      partial = path.substr(0, i);
      if (mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
        return Status::error(StatusCode::kIoError, "cannot create folder '%s': %s", partial.c_str(),
                             std::strerror(errno));
      }
    }
  }
  return Status::success();
}

// One of T2M-GPT's Mean.npy / Std.npy as float32 values, checked against the input size.
Result<std::vector<float>> read_statistic(const std::string& path, int input_dim, bool positive) {
  T2MX_ASSIGN_OR_RETURN(exporter::NpyArray array, exporter::read_npy_file(path.c_str()));
  if (array.element_count() != static_cast<std::size_t>(input_dim) || array.shape.size() > 2) {
    std::string shape;
    for (std::int64_t d : array.shape) shape += (shape.empty() ? "" : ", ") + std::to_string(d);
    return Status::error(StatusCode::kInvalidFile,
                         "%s: shape (%s), expected (%d) to match the VQ-VAE's input", path.c_str(),
                         shape.c_str(), input_dim);
  }
  T2MX_ASSIGN_OR_RETURN(std::vector<float> values, array.to_float32());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || (positive && !(values[i] > 0.0f))) {
      return Status::error(StatusCode::kInvalidFile, "%s: element %zu is %g, expected %s",
                           path.c_str(), i, static_cast<double>(values[i]),
                           positive ? "finite and > 0" : "finite");
    }
  }
  return values;
}

}  // namespace

Result<ImportedModels> import_t2mgpt_models(const std::string& vq_path, const std::string& gpt_path,
                                            const ArchitectureHints& hints) {
  T2MX_ASSIGN_OR_RETURN(StateDict vq_state, read_torch_state_dict(vq_path, "net"));
  T2MX_ASSIGN_OR_RETURN(StateDict gpt_state, read_torch_state_dict(gpt_path, "trans"));
  ImportedModels out;
  out.config = models::humanml3d_config();
  Result<models::VqConfig> vq_config = infer_vq_config(vq_state, out.config.body, hints);
  if (!vq_config.ok()) return vq_config.status().with_context("%s", vq_path.c_str());
  Result<models::GptConfig> gpt_config = infer_gpt_config(gpt_state, out.config.gpt, hints);
  if (!gpt_config.ok()) return gpt_config.status().with_context("%s", gpt_path.c_str());
  out.config.body = vq_config.value();
  out.config.gpt = gpt_config.value();
  out.config.gpt.code_dim = out.config.body.code_dim;
  if (out.config.gpt.codebook_size != out.config.body.codebook_size) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: GPT has %d codes (trans_base.tok_emb.weight) but %s has %d "
                         "(vqvae.quantizer.codebook)",
                         gpt_path.c_str(), out.config.gpt.codebook_size, vq_path.c_str(),
                         out.config.body.codebook_size);
  }
  // Unused experts, kept consistent with the GPT's token space so the config validates.
  out.config.hand.codebook_size = out.config.body.codebook_size;
  out.config.face.codebook_size = out.config.body.codebook_size;
  Status valid = models::validate_config(out.config);
  if (!valid.is_ok())
    return valid.with_context("config inferred from %s and %s", vq_path.c_str(), gpt_path.c_str());
  try {
    out.vq = models::VqVae(out.config.body);
    out.gpt = models::MultiIndexGpt(out.config.gpt);
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "building the models: %s", e.what());
  }
  T2MX_RETURN_IF_ERROR(load_t2mgpt_vq(vq_state, out.vq.get(), vq_path.c_str()));
  T2MX_RETURN_IF_ERROR(load_t2mgpt_gpt(gpt_state, out.gpt.get(), gpt_path.c_str()));
  out.vq->eval();
  out.gpt->eval();
  return out;
}

Result<T2mGptImportResult> import_t2mgpt(const T2mGptImportRequest& request) {
  if (request.mean_path.empty() != request.std_path.empty()) {
    return Status::error(StatusCode::kInvalidArgument, "--mean and --std go together (got only %s)",
                         request.mean_path.empty() ? "--std" : "--mean");
  }
  T2MX_ASSIGN_OR_RETURN(ImportedModels models,
                        import_t2mgpt_models(request.vq_path, request.gpt_path, request.hints));
  T2mGptImportResult result;
  result.config = models.config;
  result.vq_values = element_count(*models.vq);
  result.gpt_values = element_count(*models.gpt);

  std::vector<float> mean, std;
  const bool have_stats = !request.mean_path.empty();
  if (have_stats) {
    const int dim = models.config.body.input_dim;
    T2MX_ASSIGN_OR_RETURN(mean, read_statistic(request.mean_path, dim, false));
    T2MX_ASSIGN_OR_RETURN(std, read_statistic(request.std_path, dim, true));
  } else {
    result.warnings.push_back(
        "no --mean/--std given: normalisation statistics NOT written. The imported models work "
        "in T2M-GPT's normalised feature space and cannot be decoded to motion without "
        "T2M-GPT's Mean.npy and Std.npy (rerun with --mean and --std)");
  }

  T2MX_RETURN_IF_ERROR(make_folder(request.out_dir));
  const std::string config_text = models::config_to_text(models.config);
  const std::string normalization = have_stats ? "body_mean.npy body_std.npy" : "missing";
  auto save = [&](const std::string& stage, torch::nn::Module* module,
                  const std::string& source) -> Status {
    train::CheckpointMeta meta;
    meta.stage = stage;
    meta.config_text = config_text;
    meta.notes["import_source"] = "T2M-GPT " + source;
    meta.notes["normalization"] = normalization;
    train::CheckpointParts parts;
    parts.modules.emplace_back(stage, module);
    parts.torch_cpu_generator = false;
    const std::string path = request.out_dir + "/" + stage + ".ckpt";
    T2MX_RETURN_IF_ERROR(train::save_checkpoint(path, meta, parts));
    result.written.push_back(path);
    return Status::success();
  };
  T2MX_RETURN_IF_ERROR(save("vq_body", models.vq.get(), request.vq_path));
  T2MX_RETURN_IF_ERROR(save("gpt", models.gpt.get(), request.gpt_path));
  if (have_stats) {
    const std::int64_t dim = models.config.body.input_dim;
    for (const auto& [name, values] :
         {std::make_pair("body_mean.npy", &mean), std::make_pair("body_std.npy", &std)}) {
      const std::string path = request.out_dir + "/" + name;
      T2MX_RETURN_IF_ERROR(
          exporter::write_npy_file(path.c_str(), exporter::make_float32_array({dim}, *values)));
      result.written.push_back(path);
    }
  }
  return result;
}

}  // namespace t2mx::import_t2mgpt
