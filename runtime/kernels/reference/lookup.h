// Reference embedding / codebook lookup: out[i] = table[ids[i]] (fp32), or the dequantized
// row of an int8 table with one scale per row (out = scale[id] * q). ids are checked by the
// caller (runtime/kernels/kernels.h does).
#pragma once

#include <cstdint>

namespace t2mx::kernels::reference {

// table [entries][dim]; ids [count]; out [count][dim].
void embedding_lookup_f32(const float* table, int dim, const std::int32_t* ids, int count,
                          float* out);
void embedding_lookup_int8(const std::int8_t* table, const float* row_scales, int dim,
                           const std::int32_t* ids, int count, float* out);

}  // namespace t2mx::kernels::reference
