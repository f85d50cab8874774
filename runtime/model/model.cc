// Model loading: map (or borrow), verify, keep the root table.
#include "runtime/model/model.h"

#include <cstring>

#include "runtime/model/verify_model.h"

namespace t2mx::model {

Model::Model(std::optional<platform::MappedFile> mapping, const std::uint8_t* data,
             std::size_t size)
    : mapping_(std::move(mapping)), data_(data), size_(size), root_(fb::GetModel(data)) {}

Result<Model> Model::load(const char* path) {
  if (path == nullptr) return Status::error(StatusCode::kInvalidArgument, "path: null");
  auto mapped = platform::MappedFile::open(path);
  if (!mapped.ok()) return mapped.status();
  const std::uint8_t* data = mapped->data();
  const std::size_t size = mapped->size();
  Status verified = verify_model_bytes(data, size);
  if (!verified.is_ok()) return verified.with_context("%s", path);
  return Model(std::optional<platform::MappedFile>(std::move(mapped).value()), data, size);
}

Result<Model> Model::load_from_bytes(const std::uint8_t* data, std::size_t size) {
  T2MX_RETURN_IF_ERROR(verify_model_bytes(data, size));
  return Model(std::nullopt, data, size);
}

const fb::Modality* Model::modality(fb::ModalityKind kind) const {
  for (const fb::Modality* m : *root_->modalities())
    if (m->kind() == kind) return m;
  return nullptr;
}

const fb::GptBranch* Model::branch(const char* name) const {
  if (name == nullptr) return nullptr;
  const std::size_t length = std::strlen(name);
  for (const fb::GptBranch* b : *root_->gpt()->branches())
    if (b->name()->size() == length && std::memcmp(b->name()->data(), name, length) == 0) return b;
  return nullptr;
}

}  // namespace t2mx::model
