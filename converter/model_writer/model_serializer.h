// Serializes a model (the schema's object API, t2mx::fb::ModelT) into .t2mx bytes, with the
// T2MX identifier and every weight buffer 64-byte aligned, and writes files atomically.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/core/status.h"
#include "schemas/t2mx_model_generated.h"

namespace t2mx::converter {

// The schema version this writer produces, for ModelT::version.
std::unique_ptr<fb::SchemaVersion> current_schema_version();

// The finished flatbuffer. model.version must be set (throws std::invalid_argument if not).
// Deterministic: the same ModelT gives the same bytes. Does not validate the model: load the
// bytes with t2mx::model::Model::load_from_bytes for that.
std::vector<std::uint8_t> serialize_model(const fb::ModelT& model);

// serialize_model, then platform::write_file_atomically (temporary + rename: a reader, or a
// process that has the old file mapped, never sees a half-written one). Errors: kIoError
// naming the path.
Status write_model_file(const std::string& path, const fb::ModelT& model);

}  // namespace t2mx::converter
