// Avx2Lanes: the 16-lane float vector of float_kernels_impl.h as two AVX2 registers (lanes
// 0-7, 8-15), bit for bit what ScalarLanes (float_lanes_scalar.h, the specification) computes:
// the same IEEE operations, fused multiply-add where it fuses, round-half-even, the same
// reduction tree. Include only from files compiled with -mavx2 -mfma -mf16c; internal to each.
#pragma once

#include <immintrin.h>

#include <cstdint>
#include <cstring>

namespace t2mx::kernels {
namespace {

struct Avx2Lanes {
  __m256 lo, hi;

  static Avx2Lanes zero() { return {_mm256_setzero_ps(), _mm256_setzero_ps()}; }
  static Avx2Lanes set1(float x) { return {_mm256_set1_ps(x), _mm256_set1_ps(x)}; }
  static Avx2Lanes load(const float* p) { return {_mm256_loadu_ps(p), _mm256_loadu_ps(p + 8)}; }
  static Avx2Lanes load_partial(const float* p, int n, float fill = 0.0f) {
    alignas(32) float t[16];
    for (float& e : t) e = fill;
    std::memcpy(t, p, sizeof(float) * static_cast<std::size_t>(n));
    return {_mm256_load_ps(t), _mm256_load_ps(t + 8)};
  }
  static Avx2Lanes load_half(const std::uint16_t* p) {
    return {_mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))),
            _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 8)))};
  }
  static Avx2Lanes load_half_partial(const std::uint16_t* p, int n) {
    alignas(32) std::uint16_t t[16] = {};
    std::memcpy(t, p, sizeof(std::uint16_t) * static_cast<std::size_t>(n));
    return load_half(t);
  }
  void store(float* p) const {
    _mm256_storeu_ps(p, lo);
    _mm256_storeu_ps(p + 8, hi);
  }
  void store_partial(float* p, int n) const {
    alignas(32) float t[16];
    _mm256_store_ps(t, lo);
    _mm256_store_ps(t + 8, hi);
    std::memcpy(p, t, sizeof(float) * static_cast<std::size_t>(n));
  }

  friend Avx2Lanes operator+(const Avx2Lanes& a, const Avx2Lanes& b) {
    return {_mm256_add_ps(a.lo, b.lo), _mm256_add_ps(a.hi, b.hi)};
  }
  friend Avx2Lanes operator-(const Avx2Lanes& a, const Avx2Lanes& b) {
    return {_mm256_sub_ps(a.lo, b.lo), _mm256_sub_ps(a.hi, b.hi)};
  }
  friend Avx2Lanes operator*(const Avx2Lanes& a, const Avx2Lanes& b) {
    return {_mm256_mul_ps(a.lo, b.lo), _mm256_mul_ps(a.hi, b.hi)};
  }
  friend Avx2Lanes operator/(const Avx2Lanes& a, const Avx2Lanes& b) {
    return {_mm256_div_ps(a.lo, b.lo), _mm256_div_ps(a.hi, b.hi)};
  }
  static Avx2Lanes fma(const Avx2Lanes& a, const Avx2Lanes& b, const Avx2Lanes& c) {
    return {_mm256_fmadd_ps(a.lo, b.lo, c.lo), _mm256_fmadd_ps(a.hi, b.hi, c.hi)};
  }
  // max/min as ScalarLanes: a > b ? a : b (vmaxps returns its second operand unless the first
  // is greater).
  static Avx2Lanes max(const Avx2Lanes& a, const Avx2Lanes& b) {
    return {_mm256_max_ps(a.lo, b.lo), _mm256_max_ps(a.hi, b.hi)};
  }
  static Avx2Lanes min(const Avx2Lanes& a, const Avx2Lanes& b) {
    return {_mm256_min_ps(a.lo, b.lo), _mm256_min_ps(a.hi, b.hi)};
  }
  static Avx2Lanes round(const Avx2Lanes& a) {
    constexpr int kNearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
    return {_mm256_round_ps(a.lo, kNearest), _mm256_round_ps(a.hi, kNearest)};
  }
  static Avx2Lanes exp2_integer(const Avx2Lanes& n) {
    const __m256i bias = _mm256_set1_epi32(127);
    return {_mm256_castsi256_ps(
                _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n.lo), bias), 23)),
            _mm256_castsi256_ps(
                _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n.hi), bias), 23))};
  }
  static Avx2Lanes keep_first(const Avx2Lanes& a, int n) {
    alignas(32) float t[16];
    a.store(t);
    for (int i = n; i < 16; ++i) t[i] = 0.0f;
    return load(t);
  }

  // ScalarLanes' tree: (k + k+8), then (k + k+4), (k + k+2), lane 0 + lane 1.
  float reduce_sum() const {
    const __m256 s8 = _mm256_add_ps(lo, hi);
    const __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(s8), _mm256_extractf128_ps(s8, 1));
    const __m128 s2 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
    return _mm_cvtss_f32(_mm_add_ss(s2, _mm_movehdup_ps(s2)));
  }
  float reduce_max() const {
    alignas(32) float t[16];
    store(t);
    float m = t[0];
    for (int i = 1; i < 16; ++i) m = t[i] > m ? t[i] : m;
    return m;
  }
};

}  // namespace
}  // namespace t2mx::kernels
