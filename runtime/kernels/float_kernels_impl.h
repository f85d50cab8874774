// The fp32 kernels of the GPT and text encoder, written ONCE over a 16-lane float vector type V
// (float_lanes_scalar.h: the reference; x86/float_lanes_avx2.h, arm/float_lanes_neon.h: SIMD),
// so every ISA performs the same IEEE operations in the same order and gives the same bits:
// the property that lets the x86 preview and the aarch64 headset draw the same tokens
// (runtime/kernels/README.md, "Same bits on every CPU"). Each including file instantiates them
// with its own V and its own compiler flags (unnamed namespace: nothing is shared between
// files compiled with different -m flags).
//
// The rules, which define the results:
// - A sum or dot product over n elements keeps 16 lane accumulators, element i in lane i % 16,
//   added in order of i (dot products with one fused multiply-add per element), the lanes
//   combined by V::reduce_sum's fixed tree. Lanes past n add exact zeros.
// - exp is Cephes' expf with a fused Horner polynomial (x clamped to [-87.3, 88.3], n =
//   round(x log2 e), r = x - n ln2 with ln2 in two parts, e^r by a degree-5 polynomial, times
//   2^n); GELU's erf is the 13/8-degree rational approximation of Eigen's
//   generic_fast_erf_float on x clamped to [-4, 4]; QuickGELU is x / (1 + exp(-1.702 x)).
// - Whatever is element-wise is computed 16 elements at a time, the tail through a padded
//   vector, with the same operations.
// Threads never split a reduction: callers split rows, heads or output channels.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "runtime/kernels/reference/attention_step.h"

namespace t2mx::kernels {
namespace {

template <typename V>
inline V exp16(V x) {
  x = V::min(V::max(x, V::set1(-87.3f)), V::set1(88.3f));
  const V n = V::round(x * V::set1(1.44269504088896341f));
  const V minus_n = V::zero() - n;
  V r = V::fma(minus_n, V::set1(0.693359375f), x);
  r = V::fma(minus_n, V::set1(-2.12194440e-4f), r);
  V p = V::fma(V::set1(1.9875691500e-4f), r, V::set1(1.3981999507e-3f));
  p = V::fma(p, r, V::set1(8.3334519073e-3f));
  p = V::fma(p, r, V::set1(4.1665795894e-2f));
  p = V::fma(p, r, V::set1(1.6666665459e-1f));
  p = V::fma(p, r, V::set1(5.0000001201e-1f));
  const V e = V::fma(p, r * r, r) + V::set1(1.0f);
  return e * V::exp2_integer(n);
}

template <typename V>
inline V gelu_erf16(V v) {
  const V z = v * V::set1(0.70710678118654752f);
  const V x = V::max(V::min(z, V::set1(4.0f)), V::set1(-4.0f));
  const V x2 = x * x;
  V p = V::fma(x2, V::set1(-2.72614225801306e-10f), V::set1(2.77068142495902e-08f));
  p = V::fma(x2, p, V::set1(-2.10102402082508e-06f));
  p = V::fma(x2, p, V::set1(-5.69250639462346e-05f));
  p = V::fma(x2, p, V::set1(-7.34990630326855e-04f));
  p = V::fma(x2, p, V::set1(-2.95459980854025e-03f));
  p = V::fma(x2, p, V::set1(-1.60960333262415e-02f));
  p = x * p;
  V q = V::fma(x2, V::set1(-1.45660718464996e-05f), V::set1(-2.13374055278905e-04f));
  q = V::fma(x2, q, V::set1(-1.68282697438203e-03f));
  q = V::fma(x2, q, V::set1(-7.37332916720468e-03f));
  q = V::fma(x2, q, V::set1(-1.42647390514189e-02f));
  const V half_v = v * V::set1(0.5f);
  return V::fma(half_v, p / q, half_v);  // 0.5 v (1 + erf(v / sqrt 2))
}

template <typename V>
inline V quick_gelu16(V v) {
  return v / (V::set1(1.0f) + exp16(v * V::set1(-1.702f)));
}

// y = f(x) element-wise over `count` floats (in place allowed).
template <typename V, typename F>
inline void elementwise(const float* x, int count, float* y, F f) {
  int i = 0;
  for (; i + 16 <= count; i += 16) f(V::load(x + i)).store(y + i);
  if (i < count) f(V::load_partial(x + i, count - i)).store_partial(y + i, count - i);
}

template <typename V>
inline float sum16(const float* x, int n) {
  V acc = V::zero();
  int i = 0;
  for (; i + 16 <= n; i += 16) acc = acc + V::load(x + i);
  if (i < n) acc = acc + V::load_partial(x + i, n - i);
  return acc.reduce_sum();
}

template <typename V>
inline float dot16(const float* a, const float* b, int n) {
  V acc = V::zero();
  int i = 0;
  for (; i + 16 <= n; i += 16) acc = V::fma(V::load(a + i), V::load(b + i), acc);
  if (i < n) acc = V::fma(V::load_partial(a + i, n - i), V::load_partial(b + i, n - i), acc);
  return acc.reduce_sum();
}

// As dot16 with b in IEEE binary16 (converted exactly).
template <typename V>
inline float dot16_half(const float* a, const std::uint16_t* b, int n) {
  V acc = V::zero();
  int i = 0;
  for (; i + 16 <= n; i += 16) acc = V::fma(V::load(a + i), V::load_half(b + i), acc);
  if (i < n) acc = V::fma(V::load_partial(a + i, n - i), V::load_half_partial(b + i, n - i), acc);
  return acc.reduce_sum();
}

template <typename V>
inline float max16(const float* x, int n) {
  V m = V::set1(-INFINITY);
  int i = 0;
  for (; i + 16 <= n; i += 16) m = V::max(m, V::load(x + i));
  if (i < n) m = V::max(m, V::load_partial(x + i, n - i, -INFINITY));
  return m.reduce_max();
}

// One row: y = exp(x - max) / sum.
template <typename V>
inline void softmax_row(const float* x, int n, float* y) {
  const V max = V::set1(max16<V>(x, n));
  elementwise<V>(x, n, y, [&](V v) { return exp16(v - max); });
  const V inv = V::set1(1.0f / sum16<V>(y, n));
  elementwise<V>(y, n, y, [&](V v) { return v * inv; });
}

template <typename V>
void softmax_rows_impl(const float* x, int rows, int cols, float* y) {
  for (int r = 0; r < rows; ++r) {
    softmax_row<V>(x + static_cast<std::size_t>(r) * cols, cols,
                   y + static_cast<std::size_t>(r) * cols);
  }
}

// mean = sum / n; var = sum((x - mean)^2) / n; y = ((x - mean) * (1 / sqrt(var + eps))) *
// gamma + beta, the last step fused.
template <typename V>
void layer_norm_impl(const float* x, int rows, int cols, const float* gamma, const float* beta,
                     float eps, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + static_cast<std::size_t>(r) * cols;
    float* out = y + static_cast<std::size_t>(r) * cols;
    const float mean = sum16<V>(in, cols) / static_cast<float>(cols);
    const V vmean = V::set1(mean);
    V acc = V::zero();
    int i = 0;
    for (; i + 16 <= cols; i += 16) {
      const V d = V::load(in + i) - vmean;
      acc = V::fma(d, d, acc);
    }
    if (i < cols) {
      const V d = V::keep_first(V::load_partial(in + i, cols - i) - vmean, cols - i);
      acc = V::fma(d, d, acc);
    }
    const float var = acc.reduce_sum() / static_cast<float>(cols);
    const V inv = V::set1(1.0f / std::sqrt(var + eps));
    for (i = 0; i + 16 <= cols; i += 16) {
      V::fma((V::load(in + i) - vmean) * inv, V::load(gamma + i), V::load(beta + i))
          .store(out + i);
    }
    if (i < cols) {
      const int n = cols - i;
      V::fma((V::load_partial(in + i, n) - vmean) * inv, V::load_partial(gamma + i, n),
             V::load_partial(beta + i, n))
          .store_partial(out + i, n);
    }
  }
}

template <typename V>
void gelu_erf_impl(const float* x, int count, float* y) {
  elementwise<V>(x, count, y, [](V v) { return gelu_erf16(v); });
}

template <typename V>
void quick_gelu_impl(const float* x, int count, float* y) {
  elementwise<V>(x, count, y, [](V v) { return quick_gelu16(v); });
}

// out[d] = sum_p weights[p] * v[p][d], p in order, one fused multiply-add per term (rows of v
// `stride` floats apart).
template <typename V>
inline void weighted_rows(const float* weights, const float* v, std::size_t stride, int positions,
                          int n, float* out) {
  int d = 0;
  for (; d + 16 <= n; d += 16) {
    V acc = V::zero();
    for (int p = 0; p < positions; ++p) {
      acc = V::fma(V::set1(weights[p]), V::load(v + p * stride + d), acc);
    }
    acc.store(out + d);
  }
  if (d < n) {
    V acc = V::zero();
    for (int p = 0; p < positions; ++p) {
      acc = V::fma(V::set1(weights[p]), V::load_partial(v + p * stride + d, n - d), acc);
    }
    acc.store_partial(out + d, n - d);
  }
}

// One head's attention of query q over `length` keys/values (rows `stride` apart):
// s_p = (q . k_p) * (1 / sqrt(head_dim)), softmax, out = sum_p s_p v_p.
template <typename V>
inline void attend(const float* q, const float* k, const float* v, std::size_t stride, int length,
                   int head_dim, float* scores, float* out) {
  const float scale = 1.0f / std::sqrt(static_cast<float>(head_dim));
  for (int p = 0; p < length; ++p) scores[p] = dot16<V>(q, k + p * stride, head_dim) * scale;
  softmax_row<V>(scores, length, scores);
  weighted_rows<V>(scores, v, stride, length, head_dim, out);
}

template <typename V>
void attention_step_impl(const AttentionStepShape& shape, const float* q, const float* k_cache,
                         const float* v_cache, float* scores, float* out) {
  const std::size_t hd = static_cast<std::size_t>(shape.head_dim);
  for (int h = 0; h < shape.heads; ++h) {
    const std::size_t base = static_cast<std::size_t>(h) * shape.max_len * hd;
    attend<V>(q + h * hd, k_cache + base, v_cache + base, hd, shape.length, shape.head_dim,
              scores, out + h * hd);
  }
}

// Causal attention over rows [row_begin, row_end) of a whole sequence: q, k, v, out are
// [rows][heads * head_dim] (heads side by side in a row); row r attends to rows 0..r.
template <typename V>
void attention_causal_rows_impl(const float* q, const float* k, const float* v, int heads,
                                int head_dim, int row_begin, int row_end, float* scores,
                                float* out) {
  const std::size_t width = static_cast<std::size_t>(heads) * head_dim;
  for (int r = row_begin; r < row_end; ++r) {
    for (int h = 0; h < heads; ++h) {
      const std::size_t col = static_cast<std::size_t>(h) * head_dim;
      attend<V>(q + r * width + col, k + col, v + col, width, r + 1, head_dim, scores,
                out + r * width + col);
    }
  }
}

// y[r][o] = dot(x_r, w_o) + bias[o] for outputs [o_begin, o_end); w fp32 [out][in].
template <typename V>
void linear_f32_impl(const float* x, int rows, int in, const float* w, const float* bias,
                     int out, int o_begin, int o_end, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* xr = x + static_cast<std::size_t>(r) * in;
    float* yr = y + static_cast<std::size_t>(r) * out;
    for (int o = o_begin; o < o_end; ++o) {
      const float d = dot16<V>(xr, w + static_cast<std::size_t>(o) * in, in);
      yr[o] = bias != nullptr ? d + bias[o] : d;
    }
  }
}

// As linear_f32_impl with fp16 weights (converted exactly).
template <typename V>
void linear_f16_impl(const float* x, int rows, int in, const std::uint16_t* w, const float* bias,
                     int out, int o_begin, int o_end, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* xr = x + static_cast<std::size_t>(r) * in;
    float* yr = y + static_cast<std::size_t>(r) * out;
    for (int o = o_begin; o < o_end; ++o) {
      const float d = dot16_half<V>(xr, w + static_cast<std::size_t>(o) * in, in);
      yr[o] = bias != nullptr ? d + bias[o] : d;
    }
  }
}

}  // namespace
}  // namespace t2mx::kernels
