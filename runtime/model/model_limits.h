// Upper bounds the verifier holds every model to, so that "accepted by the verifier" means the
// kernels and the session run it without undefined behaviour: every size they compute in int
// stays far from overflow and every int32 accumulator is exact. Each is stated as an invariant
// in schemas/t2mx_model.fbs (schema 2.0).
#pragma once

#include <cstdint>

#include "runtime/motion/motion_limits.h"

namespace t2mx::model {

// Model.max_tokens (the longest motion in tokens) and Gpt.block_size (positions: the condition
// plus tokens). The paper's models use 50 and 51; 4096 tokens are 9 minutes at 30 fps with 4
// frames per token.
constexpr std::uint32_t kMaxTokens = 4096;
constexpr std::uint32_t kMaxBlockSize = kMaxTokens + 1;
// Model.fps, the rate the runtime emits frames at (the motion limits' highest rate).
constexpr std::uint32_t kMaxModelFps = static_cast<std::uint32_t>(motion::kMaxFps);
// max_tokens * downsampling: the longest motion in frames, no longer than any motion may be.
constexpr std::uint32_t kMaxMotionFrames = static_cast<std::uint32_t>(motion::kMaxFrames);
// VqDecoder.lookahead_frames: no conv pads more than this (dilation <= 4096, kernel 3).
constexpr std::uint32_t kMaxLookaheadFrames = 4096;
// Reduction length (in_features x taps) of an int8 layer: 65536 * 127 * 255 < 2^31, so int32
// accumulators are exact also in the VNNI kernel whose inputs are shifted to [0, 255]
// (runtime/kernels/int8_layer_spec.h).
constexpr std::uint64_t kMaxInt8ReductionLength = 65536;
// |acc| <= reduction * 127 * 255 before the bias; an int32 bias must leave that much room.
constexpr std::int64_t kInt8AccumulatorBoundPerInput = 127 * 255;

}  // namespace t2mx::model
