// The loader's gate (see verify_model.h): identifier, header and version, flatbuffers
// Verifier, then the model-level invariants and one semantic check per module.
#include "runtime/model/verify_model.h"

#include <cmath>
#include <cstring>

#include "runtime/core/printable.h"
#include "runtime/model/model_limits.h"
#include "runtime/model/model_version.h"
#include "runtime/model/verify_context.h"

namespace t2mx::model {
namespace {

constexpr std::size_t kHeaderBytes = 8;  // root offset + identifier
constexpr std::size_t kCanonicalJointValues = 55 * 3;

Status verify_header(const std::uint8_t* data, std::size_t size, fb::SchemaVersion* version) {
  if (size < kHeaderBytes)
    return Status::error(StatusCode::kInvalidFile,
                         "file: %zu bytes, shorter than the %zu-byte flatbuffer header", size,
                         kHeaderBytes);
  if (!fb::ModelBufferHasIdentifier(data)) {
    char shown[17];
    escape_unprintable(reinterpret_cast<const char*>(data + 4), 4, shown, sizeof shown);
    return Status::error(StatusCode::kInvalidFile, "file identifier: '%s', expected '%s'", shown,
                         fb::ModelIdentifier());
  }
  if (size >= FLATBUFFERS_MAX_BUFFER_SIZE)
    return Status::error(StatusCode::kInvalidFile, "file: %zu bytes, over the 2 GiB limit", size);
  flatbuffers::Verifier header_verifier(data, size);
  if (!header_verifier.VerifyBuffer<fb::FileHeader>(fb::ModelIdentifier()))
    return Status::error(StatusCode::kInvalidFile,
                         "header: root table damaged or out of range (%zu-byte file)", size);
  const fb::FileHeader* header = flatbuffers::GetRoot<fb::FileHeader>(data);
  if (header->version() == nullptr)
    return Status::error(StatusCode::kInvalidFile, "version: missing");
  *version = *header->version();
  if (version->major() != kSchemaMajor)
    return Status::error(StatusCode::kUnsupportedVersion,
                         "version: %u.%u, this runtime reads %u.x (schema major %u)",
                         version->major(), version->minor(), kSchemaMajor, kSchemaMajor);
  return Status::success();
}

Status verify_model_level(VerifyContext& ctx, const fb::Model& model) {
  const std::pair<const char*, std::uint32_t> positive[] = {{"fps", model.fps()},
                                                            {"downsampling", model.downsampling()},
                                                            {"max_tokens", model.max_tokens()}};
  for (const auto& [name, value] : positive) {
    if (value == 0) {
      auto f = ctx.path.field(name);
      return ctx.fail("0, expected >= 1");
    }
  }
  if ((model.downsampling() & (model.downsampling() - 1)) != 0) {
    auto f = ctx.path.field("downsampling");
    return ctx.fail("%u, expected a power of two", model.downsampling());
  }
  if (model.fps() > kMaxModelFps) {
    auto f = ctx.path.field("fps");
    return ctx.fail("%u, expected <= %u", model.fps(), kMaxModelFps);
  }
  if (model.max_tokens() > kMaxTokens) {
    auto f = ctx.path.field("max_tokens");
    return ctx.fail("%u, expected <= %u", model.max_tokens(), kMaxTokens);
  }
  if (static_cast<std::uint64_t>(model.max_tokens()) * model.downsampling() > kMaxMotionFrames) {
    auto f = ctx.path.field("max_tokens");
    return ctx.fail(
        "%u tokens x downsampling %u = %llu frames, expected <= %u (the longest "
        "motion)",
        model.max_tokens(), model.downsampling(),
        static_cast<unsigned long long>(model.max_tokens()) * model.downsampling(),
        kMaxMotionFrames);
  }
  if (model.pad_token() != static_cast<std::uint64_t>(model.end_token()) + 1) {
    auto f = ctx.path.field("pad_token");
    return ctx.fail("%u, expected end_token + 1 = %llu", model.pad_token(),
                    static_cast<unsigned long long>(model.end_token()) + 1);
  }
  if (const auto* offsets = model.canonical_rest_joints()) {
    auto f = ctx.path.field("canonical_rest_joints");
    if (offsets->size() != kCanonicalJointValues)
      return ctx.fail("%u values, expected %zu (55 joints x 3)", offsets->size(),
                      kCanonicalJointValues);
    for (flatbuffers::uoffset_t i = 0; i < offsets->size(); ++i) {
      if (!std::isfinite(offsets->Get(i))) {
        auto index = ctx.path.index(i);
        return ctx.fail("%g, expected finite", static_cast<double>(offsets->Get(i)));
      }
    }
  }
  auto f = ctx.path.field("modalities");
  const auto& modalities = *model.modalities();
  if (modalities.size() == 0) return ctx.fail("empty, expected at least BODY");
  bool seen[3] = {false, false, false};
  for (flatbuffers::uoffset_t i = 0; i < modalities.size(); ++i) {
    const int kind = static_cast<int>(modalities.Get(i)->kind());
    if (kind < 0 || kind > 2) {
      auto index = ctx.path.index(i);
      auto k = ctx.path.field("kind");
      return ctx.unknown_enum("ModalityKind", kind);
    }
    if (seen[kind]) {
      auto index = ctx.path.index(i);
      auto k = ctx.path.field("kind");
      return ctx.fail("%s appears twice", fb::EnumNameModalityKind(modalities.Get(i)->kind()));
    }
    seen[kind] = true;
  }
  if (!seen[static_cast<int>(fb::ModalityKind::BODY)]) return ctx.fail("no BODY modality");
  return Status::success();
}

}  // namespace

Status verify_model_bytes(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr) return Status::error(StatusCode::kInvalidArgument, "bytes: null");
  if (reinterpret_cast<std::uintptr_t>(data) % 64 != 0)
    return Status::error(StatusCode::kInvalidArgument,
                         "bytes: base address %p is not 64-byte aligned (weights are used in "
                         "place; map the file or copy it to aligned memory)",
                         static_cast<const void*>(data));
  fb::SchemaVersion version;
  T2MX_RETURN_IF_ERROR(verify_header(data, size, &version));
  flatbuffers::Verifier verifier(data, size);
  if (!fb::VerifyModelBuffer(verifier))
    return Status::error(StatusCode::kInvalidFile,
                         "file: flatbuffers verification failed (%zu bytes: truncated, or an "
                         "offset, length or required field is corrupt)",
                         size);
  const fb::Model& model = *fb::GetModel(data);
  if (model.file_size() != size)
    return Status::error(StatusCode::kInvalidFile,
                         "file_size: %llu recorded, but the file has %zu bytes (truncated, or "
                         "bytes appended)",
                         static_cast<unsigned long long>(model.file_size()), size);
  VerifyContext ctx;
  ctx.base = data;
  ctx.size = size;
  ctx.file_minor = version.minor();
  T2MX_RETURN_IF_ERROR(verify_model_level(ctx, model));
  for (flatbuffers::uoffset_t i = 0; i < model.modalities()->size(); ++i) {
    auto f = ctx.path.field("modalities");
    auto index = ctx.path.index(i);
    T2MX_RETURN_IF_ERROR(verify_modality(ctx, model, *model.modalities()->Get(i)));
  }
  T2MX_RETURN_IF_ERROR(verify_text_encoder(ctx, *model.text_encoder()));
  return verify_gpt(ctx, model, *model.gpt());
}

}  // namespace t2mx::model
