// The loader's gate: decides whether bytes are a .t2mx model this runtime can use in place.
// In order: identifier, header and version (kUnsupportedVersion for another major), the
// flatbuffers Verifier (every offset in range), then the semantic check of every invariant
// schemas/t2mx_model.fbs states (shapes against each module's configuration, scales, indices,
// alignment of every weight buffer). Messages name the field, e.g.
// "gpt.branches[1].blocks[3].attn.query.weight: shape [512,511], expected [512,512]".
#pragma once

#include <cstddef>
#include <cstdint>

#include "runtime/core/status.h"

namespace t2mx::model {

// `data` must be 64-byte aligned (else kInvalidArgument: weights are used in place). Never
// reads outside [data, data + size); never crashes on any input.
Status verify_model_bytes(const std::uint8_t* data, std::size_t size);

}  // namespace t2mx::model
