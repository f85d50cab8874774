// ModelT -> bytes (flatbuffers object API Pack, which honours force_align: 64) -> file.
#include "converter/model_writer/model_serializer.h"

#include <stdexcept>

#include "platform/atomic_file.h"
#include "runtime/model/model_version.h"

namespace t2mx::converter {

std::vector<std::uint8_t> serialize_model(const fb::ModelT& model) {
  if (model.version == nullptr)
    throw std::invalid_argument(
        "serialize_model: model.version is unset (current_schema_version())");
  flatbuffers::FlatBufferBuilder builder(1 << 20);
  // Defaults are written too, so that file_size is present and can be patched in place.
  builder.ForceDefaults(true);
  auto root = fb::Model::Pack(builder, &model);
  fb::FinishModelBuffer(builder, root);
  std::vector<std::uint8_t> bytes(builder.GetBufferPointer(),
                                  builder.GetBufferPointer() + builder.GetSize());
  // (The generated code has no mutators; Table::SetField is what they would call.)
  auto* root_table = flatbuffers::GetMutableRoot<flatbuffers::Table>(bytes.data());
  if (!root_table->SetField<std::uint64_t>(fb::Model::VT_FILE_SIZE, bytes.size(), 0))
    throw std::logic_error("serialize_model: file_size field not written");
  return bytes;
}

std::unique_ptr<fb::SchemaVersion> current_schema_version() {
  return std::make_unique<fb::SchemaVersion>(model::kSchemaMajor, model::kSchemaMinor);
}

Status write_model_file(const std::string& path, const fb::ModelT& model) {
  const std::vector<std::uint8_t> bytes = serialize_model(model);
  return platform::write_file_atomically(path, bytes.data(), bytes.size());
}

}  // namespace t2mx::converter
