// Model: a verified .t2mx model, used in place. Typed access goes straight to the flatbuffer
// tables (schemas/t2mx_model_generated.h) and TensorView (tensor_view.h): pointers into the
// model's bytes, no copies.
//
// Ownership: Model::load() maps the file read-only and the Model owns that mapping (it is
// unmapped when the Model is destroyed). Model::load_from_bytes() BORROWS the caller's bytes:
// they must stay valid and unchanged for the Model's whole life. Every pointer and view
// obtained from a Model lives as long as the Model (moving a Model keeps them valid: the bytes
// do not move).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "platform/file_mapping.h"
#include "runtime/core/result.h"
#include "schemas/t2mx_model_generated.h"

namespace t2mx::model {

class Model {
 public:
  // Maps `path` and verifies it (verify_model.h). Errors: kNotFound / kIoError from the
  // mapping, kInvalidFile naming the field at fault, kUnsupportedVersion for another major.
  static Result<Model> load(const char* path);
  // Verifies caller bytes, which must be 64-byte aligned (kInvalidArgument otherwise: the
  // weights are used in place, and int8 kernels rely on their 64-byte alignment).
  static Result<Model> load_from_bytes(const std::uint8_t* data, std::size_t size);

  Model(Model&&) noexcept = default;
  Model& operator=(Model&&) noexcept = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  // The verified root table; every invariant of the schema holds.
  const fb::Model& file() const { return *root_; }
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  // True when this Model owns a mapping (load), false when it borrows (load_from_bytes).
  bool owns_bytes() const { return mapping_.has_value(); }

  const fb::SchemaVersion& version() const { return *root_->version(); }
  const fb::TextEncoder& text_encoder() const { return *root_->text_encoder(); }
  const fb::Gpt& gpt() const { return *root_->gpt(); }
  // The modality of `kind`, or null when the file has none.
  const fb::Modality* modality(fb::ModalityKind kind) const;
  // The branch called `name`, or null.
  const fb::GptBranch* branch(const char* name) const;

 private:
  Model(std::optional<platform::MappedFile> mapping, const std::uint8_t* data, std::size_t size);

  std::optional<platform::MappedFile> mapping_;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  const fb::Model* root_ = nullptr;
};

}  // namespace t2mx::model
