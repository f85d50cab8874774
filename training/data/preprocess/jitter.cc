// Jitter measure and zero-phase low-pass filter (see jitter.h).
#include "training/data/preprocess/jitter.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <vector>

#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/rotation.h"

namespace t2mx::data {
namespace {

using motion::kNumJoints;

constexpr double kPi = 3.14159265358979323846;

// In-place iterative radix-2 FFT; data.size() must be a power of two.
void fft(std::vector<std::complex<double>>& data) {
  const size_t n = data.size();
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(data[i], data[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * kPi / static_cast<double>(len);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = data[i + k];
        const std::complex<double> v = data[i + k + len / 2] * w;
        data[i + k] = u + v;
        data[i + k + len / 2] = u - v;
        w *= step;
      }
    }
  }
}

// World positions of all joints of every frame: frames x 55 x 3.
std::vector<float> joint_positions(const motion::SmplxSequence& s,
                                   const motion::Skeleton& canonical) {
  std::vector<float> positions(s.frames.size() * kNumJoints * 3);
  motion::PosedJoints posed;
  for (size_t f = 0; f < s.frames.size(); ++f) {
    motion::pose_frame_joints(canonical, s.frames[f], &posed);
    std::memcpy(&positions[f * kNumJoints * 3], posed.positions, sizeof posed.positions);
  }
  return positions;
}

struct Butterworth {
  double b0, b1, b2, a1, a2;
};

Butterworth design_lowpass(double cutoff_hz, double fps) {
  const double k = std::tan(kPi * cutoff_hz / fps);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  Butterworth c;
  c.b0 = k * k * norm;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0 * (k * k - 1.0) * norm;
  c.a2 = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
  return c;
}

// One causal pass (direct form II transposed) starting at steady state for x[0].
void filter_pass(const Butterworth& c, std::vector<double>& x) {
  double z2 = (c.b2 - c.a2) * x[0];
  double z1 = (c.b1 - c.a1) * x[0] + z2;
  for (double& v : x) {
    const double in = v;
    const double out = c.b0 * in + z1;
    z1 = c.b1 * in - c.a1 * out + z2;
    z2 = c.b2 * in - c.a2 * out;
    v = out;
  }
}

}  // namespace

void lowpass_series(float* values, int count, int stride, float cutoff_hz, float fps) {
  if (count < 2 || !(cutoff_hz > 0.0f && cutoff_hz < fps / 2.0f)) return;
  const Butterworth c = design_lowpass(cutoff_hz, fps);
  // Odd reflection about both ends (scipy's filtfilt padding), long enough for the filter's
  // transient: about three periods of the cutoff, at most count - 1. Clamped in double before
  // the cast: for a tiny cutoff 3 * fps / cutoff is far past int (the cast was undefined and
  // gave a negative pad, then writes before the buffer).
  const double periods = std::ceil(3.0 * static_cast<double>(fps) / cutoff_hz);
  const int pad = !(periods < count - 1) ? count - 1 : static_cast<int>(periods);
  std::vector<double> x(static_cast<size_t>(count + 2 * pad));
  const double first = values[0];
  const double last = values[static_cast<size_t>(count - 1) * stride];
  for (int i = 0; i < pad; ++i) {
    x[i] = 2.0 * first - values[static_cast<size_t>(pad - i) * stride];
    x[pad + count + i] = 2.0 * last - values[static_cast<size_t>(count - 2 - i) * stride];
  }
  for (int i = 0; i < count; ++i) x[pad + i] = values[static_cast<size_t>(i) * stride];
  filter_pass(c, x);
  std::reverse(x.begin(), x.end());
  filter_pass(c, x);
  std::reverse(x.begin(), x.end());
  for (int i = 0; i < count; ++i) values[static_cast<size_t>(i) * stride] = float(x[pad + i]);
}

Result<double> measure_jitter(const motion::SmplxSequence& s, const motion::Skeleton& canonical,
                              float cutoff_hz) {
  T2MX_RETURN_IF_ERROR(motion::validate_sequence(s.view()));
  const int t = static_cast<int>(s.frames.size());
  if (t < 8) {
    return Status::error(StatusCode::kInvalidArgument, "jitter: %d frames, need at least 8", t);
  }
  if (!(cutoff_hz > 0.0f) || !(cutoff_hz < s.fps / 2.0f)) {
    return Status::error(StatusCode::kInvalidArgument, "jitter: cutoff %g Hz not in (0, %g)",
                         double(cutoff_hz), double(s.fps) / 2.0);
  }
  const std::vector<float> positions = joint_positions(s, canonical);
  size_t n = 1;
  while (n < static_cast<size_t>(2 * t)) n <<= 1;
  const double bin_hz = static_cast<double>(s.fps) / static_cast<double>(n);
  std::vector<std::complex<double>> spectrum(n);
  double high = 0.0;
  double total = 0.0;
  const double mean_t = (t - 1) / 2.0;
  double var_t = 0.0;
  for (int i = 0; i < t; ++i) var_t += (i - mean_t) * (i - mean_t);
  for (int channel = 0; channel < kNumJoints * 3; ++channel) {
    double mean = 0.0;
    double cov = 0.0;
    for (int i = 0; i < t; ++i)
      mean += positions[static_cast<size_t>(i) * kNumJoints * 3 + channel];
    mean /= t;
    for (int i = 0; i < t; ++i) {
      cov += (i - mean_t) * (positions[static_cast<size_t>(i) * kNumJoints * 3 + channel] - mean);
    }
    const double slope = cov / var_t;
    std::fill(spectrum.begin(), spectrum.end(), std::complex<double>(0.0, 0.0));
    for (int i = 0; i < t; ++i) {
      const double detrended = positions[static_cast<size_t>(i) * kNumJoints * 3 + channel] - mean -
                               slope * (i - mean_t);
      const double hann = 0.5 - 0.5 * std::cos(2.0 * kPi * (i + 0.5) / t);
      spectrum[i] = detrended * hann;
    }
    fft(spectrum);
    for (size_t k = 1; k <= n / 2; ++k) {
      const double power = std::norm(spectrum[k]);
      total += power;
      if (k * bin_hz > cutoff_hz) high += power;
    }
  }
  return total > 0.0 ? high / total : 0.0;
}

Status lowpass_sequence(const motion::SmplxSequence& in, float cutoff_hz,
                        motion::SmplxSequence* out) {
  const int t = static_cast<int>(in.frames.size());
  if (t < 2) {
    return Status::error(StatusCode::kInvalidArgument, "lowpass: %d frames, need at least 2", t);
  }
  if (!(cutoff_hz > 0.0f) || !(cutoff_hz < in.fps / 2.0f)) {
    return Status::error(StatusCode::kInvalidArgument, "lowpass: cutoff %g Hz not in (0, %g)",
                         double(cutoff_hz), double(in.fps) / 2.0);
  }
  if (out != &in) *out = in;
  // Quaternions of every joint, frames x 55 x 4, signs continuous along time.
  std::vector<float> quats(static_cast<size_t>(t) * kNumJoints * 4);
  for (int f = 0; f < t; ++f) {
    float pose[kNumJoints][3];
    motion::frame_to_full_pose(out->frames[f], pose);
    for (int j = 0; j < kNumJoints; ++j) {
      motion::Quat q = motion::axis_angle_to_quat(pose[j]);
      float* dst = &quats[(static_cast<size_t>(f) * kNumJoints + j) * 4];
      if (f > 0) {
        const float* prev = dst - kNumJoints * 4;
        if (prev[0] * q.w + prev[1] * q.x + prev[2] * q.y + prev[3] * q.z < 0.0f) {
          q = {-q.w, -q.x, -q.y, -q.z};
        }
      }
      dst[0] = q.w;
      dst[1] = q.x;
      dst[2] = q.y;
      dst[3] = q.z;
    }
  }
  for (int c = 0; c < kNumJoints * 4; ++c) {
    lowpass_series(&quats[c], t, kNumJoints * 4, cutoff_hz, in.fps);
  }
  const int scalar_stride = static_cast<int>(sizeof(motion::SmplxFrame) / sizeof(float));
  for (int k = 0; k < 3; ++k) {
    lowpass_series(&out->frames[0].translation[k], t, scalar_stride, cutoff_hz, in.fps);
  }
  for (int e = 0; e < out->num_expression; ++e) {
    lowpass_series(&out->frames[0].expression[e], t, scalar_stride, cutoff_hz, in.fps);
  }
  for (int f = 0; f < t; ++f) {
    float pose[kNumJoints][3];
    for (int j = 0; j < kNumJoints; ++j) {
      const float* q = &quats[(static_cast<size_t>(f) * kNumJoints + j) * 4];
      const float norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      motion::Quat unit{q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm};
      motion::quat_to_axis_angle(unit, pose[j]);
    }
    motion::full_pose_to_frame(pose, &out->frames[f]);
  }
  return Status::success();
}

Result<double> mean_joint_distance(const motion::SmplxSequence& a, const motion::SmplxSequence& b,
                                   const motion::Skeleton& canonical) {
  if (a.frames.size() != b.frames.size() || a.frames.empty()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "mean_joint_distance: %zu and %zu frames (need equal, > 0)",
                         a.frames.size(), b.frames.size());
  }
  const std::vector<float> pa = joint_positions(a, canonical);
  const std::vector<float> pb = joint_positions(b, canonical);
  double sum = 0.0;
  for (size_t i = 0; i < pa.size(); i += 3) {
    const double dx = pa[i] - pb[i];
    const double dy = pa[i + 1] - pb[i + 1];
    const double dz = pa[i + 2] - pb[i + 2];
    sum += std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return sum / static_cast<double>(pa.size() / 3);
}

}  // namespace t2mx::data
