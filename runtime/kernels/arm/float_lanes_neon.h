// NeonLanes: the 16-lane float vector of float_kernels_impl.h as four AArch64 NEON registers
// (lanes 0-3, 4-7, 8-11, 12-15), bit for bit what ScalarLanes (float_lanes_scalar.h, the
// specification) computes: the same IEEE operations, fused multiply-add where it fuses,
// round-half-even, the same reduction tree. Baseline ARMv8.0 NEON. Internal to each includer.
#pragma once

#include <arm_neon.h>

#include <cstdint>
#include <cstring>

namespace t2mx::kernels {
namespace {

struct NeonLanes {
  float32x4_t q[4];

  static NeonLanes zero() { return set1(0.0f); }
  static NeonLanes set1(float x) {
    const float32x4_t v = vdupq_n_f32(x);
    return {{v, v, v, v}};
  }
  static NeonLanes load(const float* p) {
    return {{vld1q_f32(p), vld1q_f32(p + 4), vld1q_f32(p + 8), vld1q_f32(p + 12)}};
  }
  static NeonLanes load_partial(const float* p, int n, float fill = 0.0f) {
    float t[16];
    for (float& e : t) e = fill;
    std::memcpy(t, p, sizeof(float) * static_cast<std::size_t>(n));
    return load(t);
  }
  static NeonLanes load_half(const std::uint16_t* p) {
    NeonLanes r;
    for (int i = 0; i < 4; ++i) {
      r.q[i] = vcvt_f32_f16(vreinterpret_f16_u16(vld1_u16(p + 4 * i)));
    }
    return r;
  }
  static NeonLanes load_half_partial(const std::uint16_t* p, int n) {
    std::uint16_t t[16] = {};
    std::memcpy(t, p, sizeof(std::uint16_t) * static_cast<std::size_t>(n));
    return load_half(t);
  }
  void store(float* p) const {
    for (int i = 0; i < 4; ++i) vst1q_f32(p + 4 * i, q[i]);
  }
  void store_partial(float* p, int n) const {
    float t[16];
    store(t);
    std::memcpy(p, t, sizeof(float) * static_cast<std::size_t>(n));
  }

  template <typename Op>
  static NeonLanes each(const NeonLanes& a, const NeonLanes& b, Op op) {
    return {{op(a.q[0], b.q[0]), op(a.q[1], b.q[1]), op(a.q[2], b.q[2]), op(a.q[3], b.q[3])}};
  }
  friend NeonLanes operator+(const NeonLanes& a, const NeonLanes& b) {
    return each(a, b, [](float32x4_t x, float32x4_t y) { return vaddq_f32(x, y); });
  }
  friend NeonLanes operator-(const NeonLanes& a, const NeonLanes& b) {
    return each(a, b, [](float32x4_t x, float32x4_t y) { return vsubq_f32(x, y); });
  }
  friend NeonLanes operator*(const NeonLanes& a, const NeonLanes& b) {
    return each(a, b, [](float32x4_t x, float32x4_t y) { return vmulq_f32(x, y); });
  }
  friend NeonLanes operator/(const NeonLanes& a, const NeonLanes& b) {
    return each(a, b, [](float32x4_t x, float32x4_t y) { return vdivq_f32(x, y); });
  }
  static NeonLanes fma(const NeonLanes& a, const NeonLanes& b, const NeonLanes& c) {
    NeonLanes r;
    for (int i = 0; i < 4; ++i) r.q[i] = vfmaq_f32(c.q[i], a.q[i], b.q[i]);
    return r;
  }
  // a > b ? a : b exactly as ScalarLanes (vmaxq_f32 orders signed zeros differently).
  static NeonLanes max(const NeonLanes& a, const NeonLanes& b) {
    return each(a, b, [](float32x4_t x, float32x4_t y) { return vbslq_f32(vcgtq_f32(x, y), x, y); });
  }
  static NeonLanes min(const NeonLanes& a, const NeonLanes& b) {
    return each(a, b, [](float32x4_t x, float32x4_t y) { return vbslq_f32(vcltq_f32(x, y), x, y); });
  }
  static NeonLanes round(const NeonLanes& a) {
    NeonLanes r;
    for (int i = 0; i < 4; ++i) r.q[i] = vrndnq_f32(a.q[i]);
    return r;
  }
  static NeonLanes exp2_integer(const NeonLanes& n) {
    NeonLanes r;
    const int32x4_t bias = vdupq_n_s32(127);
    for (int i = 0; i < 4; ++i) {
      r.q[i] = vreinterpretq_f32_s32(vshlq_n_s32(vaddq_s32(vcvtq_s32_f32(n.q[i]), bias), 23));
    }
    return r;
  }
  static NeonLanes keep_first(const NeonLanes& a, int n) {
    float t[16];
    a.store(t);
    for (int i = n; i < 16; ++i) t[i] = 0.0f;
    return load(t);
  }

  // ScalarLanes' tree: (k + k+8), then (k + k+4), (k + k+2), lane 0 + lane 1.
  float reduce_sum() const {
    const float32x4_t s8a = vaddq_f32(q[0], q[2]), s8b = vaddq_f32(q[1], q[3]);
    const float32x4_t s4 = vaddq_f32(s8a, s8b);
    const float32x2_t s2 = vadd_f32(vget_low_f32(s4), vget_high_f32(s4));
    return vget_lane_f32(s2, 0) + vget_lane_f32(s2, 1);
  }
  float reduce_max() const {
    float t[16];
    store(t);
    float m = t[0];
    for (int i = 1; i < 16; ++i) m = t[i] > m ? t[i] : m;
    return m;
  }
};

}  // namespace
}  // namespace t2mx::kernels
