// Reference lookups (see lookup.h).
#include "runtime/kernels/reference/lookup.h"

#include <cstddef>
#include <cstring>

namespace t2mx::kernels::reference {

void embedding_lookup_f32(const float* table, int dim, const std::int32_t* ids, int count,
                          float* out) {
  for (int i = 0; i < count; ++i) {
    std::memcpy(out + static_cast<std::size_t>(i) * dim,
                table + static_cast<std::size_t>(ids[i]) * dim, sizeof(float) * dim);
  }
}

void embedding_lookup_int8(const std::int8_t* table, const float* row_scales, int dim,
                           const std::int32_t* ids, int count, float* out) {
  for (int i = 0; i < count; ++i) {
    const std::int8_t* row = table + static_cast<std::size_t>(ids[i]) * dim;
    const float scale = row_scales[ids[i]];
    float* o = out + static_cast<std::size_t>(i) * dim;
    for (int d = 0; d < dim; ++d) o[d] = scale * static_cast<float>(row[d]);
  }
}

}  // namespace t2mx::kernels::reference
