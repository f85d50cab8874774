// The model part of the C API (runtime/include/t2mx/t2mx.h): open/close and info getters
// over t2mx::model::Model, and the MotionModel every session of the model shares. No exception
// can escape (the runtime is built without them); the handle is allocated with nothrow new.
#include <new>

#include "runtime/capi/capi_handles.h"
#include "runtime/model/model_version.h"
#include "runtime/model/tensor_view.h"

namespace {

using t2mx::capi::report;
using t2mx::capi::report_error;

// The options as the session layer takes them; kInvalidArgument for an unknown backend.
t2mx::Result<t2mx::session::MotionModelOptions> motion_options(const t2mx_model_options* options) {
  t2mx::session::MotionModelOptions o;
  if (options == nullptr) return o;
  switch (options->decoder_backend) {
    case T2MX_DECODER_BACKEND_T2MX:
      o.decoder_backend = t2mx::vq::DecoderBackend::kT2mx;
      return o;
    case T2MX_DECODER_BACKEND_XNNPACK:
      o.decoder_backend = t2mx::vq::DecoderBackend::kXnnpack;
      return o;
  }
  return t2mx::Status::error(t2mx::StatusCode::kInvalidArgument,
                             "options.decoder_backend: %u is no backend (0 t2mx, 1 xnnpack)",
                             static_cast<unsigned>(options->decoder_backend));
}

t2mx_status_code finish_open(t2mx::Result<t2mx::model::Model> loaded,
                             const t2mx::session::MotionModelOptions& options, t2mx_model** model,
                             t2mx_error* error) {
  if (!loaded.ok()) return report(loaded.status(), error);
  auto* handle = new (std::nothrow) t2mx_model(std::move(loaded).value());
  if (handle == nullptr) {
    return report_error(error, t2mx::StatusCode::kOutOfMemory, "model: handle allocation");
  }
  // Prepared once here, against the model's final address (the GPT keeps a pointer to it).
  auto motion = t2mx::session::MotionModel::prepare(handle->model, nullptr, options);
  if (motion.ok()) {
    handle->motion = std::move(motion).value();
  } else {
    handle->motion_status = motion.status();
  }
  *model = handle;
  return t2mx::capi::report_ok(error);
}

const t2mx::fb::Modality* modality_at(const t2mx_model* model, uint32_t index) {
  if (model == nullptr || index >= model->model.file().modalities()->size()) return nullptr;
  return model->model.file().modalities()->Get(index);
}

const t2mx::fb::GptBranch* branch_at(const t2mx_model* model, uint32_t index) {
  if (model == nullptr || index >= model->model.gpt().branches()->size()) return nullptr;
  return model->model.gpt().branches()->Get(index);
}

}  // namespace

extern "C" {

const char* t2mx_version(void) {
  return t2mx::model::t2mx_version_string();
}
uint32_t t2mx_schema_major(void) {
  return t2mx::model::kSchemaMajor;
}
uint32_t t2mx_schema_minor(void) {
  return t2mx::model::kSchemaMinor;
}

const char* t2mx_status_code_name(t2mx_status_code code) {
  return t2mx::status_code_name(static_cast<t2mx::StatusCode>(code));
}

void t2mx_model_options_init(t2mx_model_options* options) {
  if (options != nullptr) options->decoder_backend = T2MX_DECODER_BACKEND_T2MX;
}

t2mx_status_code t2mx_model_open(const char* path, t2mx_model** model, t2mx_error* error) {
  return t2mx_model_open_with_options(path, nullptr, model, error);
}

t2mx_status_code t2mx_model_open_with_options(const char* path, const t2mx_model_options* options,
                                              t2mx_model** model, t2mx_error* error) {
  if (model == nullptr)
    return report_error(error, t2mx::StatusCode::kInvalidArgument, "model: null");
  *model = nullptr;
  if (path == nullptr) return report_error(error, t2mx::StatusCode::kInvalidArgument, "path: null");
  auto o = motion_options(options);
  if (!o.ok()) return report(o.status(), error);
  return finish_open(t2mx::model::Model::load(path), *o, model, error);
}

t2mx_status_code t2mx_model_open_bytes(const void* data, size_t size, t2mx_model** model,
                                       t2mx_error* error) {
  return t2mx_model_open_bytes_with_options(data, size, nullptr, model, error);
}

t2mx_status_code t2mx_model_open_bytes_with_options(const void* data, size_t size,
                                                    const t2mx_model_options* options,
                                                    t2mx_model** model, t2mx_error* error) {
  if (model == nullptr)
    return report_error(error, t2mx::StatusCode::kInvalidArgument, "model: null");
  *model = nullptr;
  auto o = motion_options(options);
  if (!o.ok()) return report(o.status(), error);
  return finish_open(
      t2mx::model::Model::load_from_bytes(static_cast<const std::uint8_t*>(data), size), *o, model,
      error);
}

uint64_t t2mx_model_decoder_prepared_bytes(const t2mx_model* model) {
  if (model == nullptr || model->motion == nullptr) return 0;
  return model->motion->decoder_prepared_bytes();
}

t2mx_status_code t2mx_model_close(t2mx_model* model, t2mx_error* error) {
  return t2mx::capi::close_unless_in_use(model, "model", error);
}

uint32_t t2mx_model_fps(const t2mx_model* model) {
  return model ? model->model.file().fps() : 0;
}
uint32_t t2mx_model_downsampling(const t2mx_model* model) {
  return model ? model->model.file().downsampling() : 0;
}
uint32_t t2mx_model_max_tokens(const t2mx_model* model) {
  return model ? model->model.file().max_tokens() : 0;
}

uint32_t t2mx_model_num_modalities(const t2mx_model* model) {
  return model ? model->model.file().modalities()->size() : 0;
}
const char* t2mx_model_modality_name(const t2mx_model* model, uint32_t index) {
  const auto* m = modality_at(model, index);
  return m ? t2mx::model::modality_name(m->kind()) : nullptr;
}
uint32_t t2mx_model_modality_feature_dim(const t2mx_model* model, uint32_t index) {
  const auto* m = modality_at(model, index);
  return m ? m->feature_dim() : 0;
}

uint32_t t2mx_model_num_branches(const t2mx_model* model) {
  return model ? model->model.gpt().branches()->size() : 0;
}
const char* t2mx_model_branch_name(const t2mx_model* model, uint32_t index) {
  const auto* b = branch_at(model, index);
  return b ? b->name()->c_str() : nullptr;
}
const char* t2mx_model_branch_modality(const t2mx_model* model, uint32_t index) {
  const auto* b = branch_at(model, index);
  return b ? t2mx::model::modality_name(b->modality()) : nullptr;
}

}  // extern "C"
