// Rotation helpers (see rotation.h). Conversions compute in double internally: they run a few
// hundred times per frame at most, and double keeps them accurate near 0 and pi.
#include "runtime/motion/rotation.h"

#include <cmath>

namespace t2mx::motion {
namespace {

constexpr double kPi = 3.14159265358979323846;

void normalise(double v[3]) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n > 0.0) {
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
  }
}

void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

double dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// A unit vector perpendicular to unit vector v.
void any_perpendicular(const double v[3], double out[3]) {
  // Cross with the coordinate axis least aligned with v.
  const double ax = std::fabs(v[0]), ay = std::fabs(v[1]), az = std::fabs(v[2]);
  double axis[3] = {0.0, 0.0, 0.0};
  if (ax <= ay && ax <= az) {
    axis[0] = 1.0;
  } else if (ay <= az) {
    axis[1] = 1.0;
  } else {
    axis[2] = 1.0;
  }
  cross(v, axis, out);
  normalise(out);
}

}  // namespace

void set_identity(float r[9]) {
  for (int i = 0; i < 9; ++i) r[i] = (i % 4 == 0) ? 1.0f : 0.0f;
}

void multiply(const float a[9], const float b[9], float out[9]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    }
  }
}

void multiply_transposed_left(const float a[9], const float b[9], float out[9]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out[3 * i + j] = a[i] * b[j] + a[3 + i] * b[3 + j] + a[6 + i] * b[6 + j];
    }
  }
}

void rotate(const float r[9], const float v[3], float out[3]) {
  const float x = v[0], y = v[1], z = v[2];
  out[0] = r[0] * x + r[1] * y + r[2] * z;
  out[1] = r[3] * x + r[4] * y + r[5] * z;
  out[2] = r[6] * x + r[7] * y + r[8] * z;
}

void rotate_transposed(const float r[9], const float v[3], float out[3]) {
  const float x = v[0], y = v[1], z = v[2];
  out[0] = r[0] * x + r[3] * y + r[6] * z;
  out[1] = r[1] * x + r[4] * y + r[7] * z;
  out[2] = r[2] * x + r[5] * y + r[8] * z;
}

void transpose(const float r[9], float out[9]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[3 * i + j] = r[3 * j + i];
  }
}

void axis_angle_to_matrix(const float aa[3], float r[9]) {
  const double x = aa[0], y = aa[1], z = aa[2];
  const double theta2 = x * x + y * y + z * z;
  double a, b;  // R = I + a K + b K^2, K = [aa]_x (not normalised)
  if (theta2 < 1e-8) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  // K^2 = aa aa^T - theta2 I.
  r[0] = static_cast<float>(1.0 + b * (x * x - theta2));
  r[1] = static_cast<float>(-a * z + b * x * y);
  r[2] = static_cast<float>(a * y + b * x * z);
  r[3] = static_cast<float>(a * z + b * x * y);
  r[4] = static_cast<float>(1.0 + b * (y * y - theta2));
  r[5] = static_cast<float>(-a * x + b * y * z);
  r[6] = static_cast<float>(-a * y + b * x * z);
  r[7] = static_cast<float>(a * x + b * y * z);
  r[8] = static_cast<float>(1.0 + b * (z * z - theta2));
}

void matrix_to_axis_angle(const float r[9], float aa[3]) {
  // Skew part = sin(theta) * axis; symmetric part gives cos(theta) and, near pi, the axis.
  double s[3] = {0.5 * (double(r[7]) - r[5]), 0.5 * (double(r[2]) - r[6]),
                 0.5 * (double(r[3]) - r[1])};
  const double sin_theta = std::sqrt(dot(s, s));
  double cos_theta = 0.5 * (double(r[0]) + r[4] + r[8] - 1.0);
  if (cos_theta > 1.0) cos_theta = 1.0;
  if (cos_theta < -1.0) cos_theta = -1.0;
  const double theta = std::atan2(sin_theta, cos_theta);
  if (theta < 1e-6) {
    // First order: R ~ I + [aa]_x.
    aa[0] = static_cast<float>(s[0]);
    aa[1] = static_cast<float>(s[1]);
    aa[2] = static_cast<float>(s[2]);
    return;
  }
  if (cos_theta > -0.5) {
    // Away from pi the skew part is well conditioned.
    const double k = theta / sin_theta;
    aa[0] = static_cast<float>(s[0] * k);
    aa[1] = static_cast<float>(s[1] * k);
    aa[2] = static_cast<float>(s[2] * k);
    return;
  }
  // Near pi: n n^T = (sym(R) - cos I) / (1 - cos); take the largest diagonal for the axis.
  const double one_minus_cos = 1.0 - cos_theta;
  double m[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      m[i][j] = (0.5 * (double(r[3 * i + j]) + r[3 * j + i]) - (i == j ? cos_theta : 0.0)) /
                one_minus_cos;
    }
  }
  int k = 0;
  if (m[1][1] > m[k][k]) k = 1;
  if (m[2][2] > m[k][k]) k = 2;
  double n[3];
  const double nk = std::sqrt(m[k][k] > 0.0 ? m[k][k] : 0.0);
  for (int i = 0; i < 3; ++i) n[i] = (i == k) ? nk : m[k][i] / nk;
  normalise(n);
  if (dot(n, s) < 0.0) {
    n[0] = -n[0];
    n[1] = -n[1];
    n[2] = -n[2];
  }
  aa[0] = static_cast<float>(n[0] * theta);
  aa[1] = static_cast<float>(n[1] * theta);
  aa[2] = static_cast<float>(n[2] * theta);
}

void matrix_to_rotation_6d(const float r[9], float d[6]) {
  d[0] = r[0];
  d[1] = r[3];
  d[2] = r[6];
  d[3] = r[1];
  d[4] = r[4];
  d[5] = r[7];
}

void rotation_6d_to_matrix(const float d[6], float r[9]) {
  double x[3] = {d[0], d[1], d[2]};
  const double b[3] = {d[3], d[4], d[5]};
  if (dot(x, x) < 1e-20) {
    x[0] = 1.0;
    x[1] = 0.0;
    x[2] = 0.0;
  }
  normalise(x);
  double z[3];
  cross(x, b, z);
  if (dot(z, z) < 1e-20) {
    // b parallel to x (or zero): any z perpendicular to x makes a valid rotation.
    any_perpendicular(x, z);
  }
  normalise(z);
  double y[3];
  cross(z, x, y);
  for (int i = 0; i < 3; ++i) {
    r[3 * i + 0] = static_cast<float>(x[i]);
    r[3 * i + 1] = static_cast<float>(y[i]);
    r[3 * i + 2] = static_cast<float>(z[i]);
  }
}

void quat_to_matrix(const Quat& q, float r[9]) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  const double n = w * w + x * x + y * y + z * z;
  const double s = n > 0.0 ? 2.0 / n : 0.0;
  r[0] = static_cast<float>(1.0 - s * (y * y + z * z));
  r[1] = static_cast<float>(s * (x * y - w * z));
  r[2] = static_cast<float>(s * (x * z + w * y));
  r[3] = static_cast<float>(s * (x * y + w * z));
  r[4] = static_cast<float>(1.0 - s * (x * x + z * z));
  r[5] = static_cast<float>(s * (y * z - w * x));
  r[6] = static_cast<float>(s * (x * z - w * y));
  r[7] = static_cast<float>(s * (y * z + w * x));
  r[8] = static_cast<float>(1.0 - s * (x * x + y * y));
}

Quat matrix_to_quat(const float r[9]) {
  // Shepperd: pick the largest of w, x, y, z to divide by.
  const double m00 = r[0], m11 = r[4], m22 = r[8];
  const double trace = m00 + m11 + m22;
  double w, x, y, z;
  if (trace > 0.0) {
    const double s = 2.0 * std::sqrt(trace + 1.0);
    w = 0.25 * s;
    x = (double(r[7]) - r[5]) / s;
    y = (double(r[2]) - r[6]) / s;
    z = (double(r[3]) - r[1]) / s;
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m00 - m11 - m22);
    w = (double(r[7]) - r[5]) / s;
    x = 0.25 * s;
    y = (double(r[1]) + r[3]) / s;
    z = (double(r[2]) + r[6]) / s;
  } else if (m11 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m11 - m00 - m22);
    w = (double(r[2]) - r[6]) / s;
    x = (double(r[1]) + r[3]) / s;
    y = 0.25 * s;
    z = (double(r[5]) + r[7]) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m22 - m00 - m11);
    w = (double(r[3]) - r[1]) / s;
    x = (double(r[2]) + r[6]) / s;
    y = (double(r[5]) + r[7]) / s;
    z = 0.25 * s;
  }
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  const double sign = w < 0.0 ? -1.0 : 1.0;
  Quat q;
  q.w = static_cast<float>(sign * w / n);
  q.x = static_cast<float>(sign * x / n);
  q.y = static_cast<float>(sign * y / n);
  q.z = static_cast<float>(sign * z / n);
  return q;
}

Quat axis_angle_to_quat(const float aa[3]) {
  const double x = aa[0], y = aa[1], z = aa[2];
  const double theta = std::sqrt(x * x + y * y + z * z);
  // sin(theta/2)/theta, with its series near zero.
  const double k = theta < 1e-4 ? 0.5 - theta * theta / 48.0 : std::sin(0.5 * theta) / theta;
  Quat q;
  q.w = static_cast<float>(std::cos(0.5 * theta));
  q.x = static_cast<float>(x * k);
  q.y = static_cast<float>(y * k);
  q.z = static_cast<float>(z * k);
  return q;
}

void quat_to_axis_angle(const Quat& q_in, float aa[3]) {
  double w = q_in.w, x = q_in.x, y = q_in.y, z = q_in.z;
  if (w < 0.0) {
    w = -w;
    x = -x;
    y = -y;
    z = -z;
  }
  const double s = std::sqrt(x * x + y * y + z * z);
  const double theta = 2.0 * std::atan2(s, w);
  const double k = s < 1e-8 ? 2.0 / (w > 0.0 ? w : 1.0) : theta / s;
  aa[0] = static_cast<float>(x * k);
  aa[1] = static_cast<float>(y * k);
  aa[2] = static_cast<float>(z * k);
}

Quat quat_multiply(const Quat& a, const Quat& b) {
  Quat q;
  q.w = a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z;
  q.x = a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y;
  q.y = a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x;
  q.z = a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w;
  return q;
}

Quat quat_conjugate(const Quat& q) {
  Quat c;
  c.w = q.w;
  c.x = -q.x;
  c.y = -q.y;
  c.z = -q.z;
  return c;
}

void quat_rotate(const Quat& q, const float v[3], float out[3]) {
  // v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z).
  const float ux = q.x, uy = q.y, uz = q.z;
  const float tx = 2.0f * (uy * v[2] - uz * v[1]);
  const float ty = 2.0f * (uz * v[0] - ux * v[2]);
  const float tz = 2.0f * (ux * v[1] - uy * v[0]);
  const float ox = v[0] + q.w * tx + (uy * tz - uz * ty);
  const float oy = v[1] + q.w * ty + (uz * tx - ux * tz);
  const float oz = v[2] + q.w * tz + (ux * ty - uy * tx);
  out[0] = ox;
  out[1] = oy;
  out[2] = oz;
}

Quat quat_slerp(const Quat& a, const Quat& b_in, float t) {
  double bw = b_in.w, bx = b_in.x, by = b_in.y, bz = b_in.z;
  double d = double(a.w) * bw + double(a.x) * bx + double(a.y) * by + double(a.z) * bz;
  if (d < 0.0) {  // shorter arc
    d = -d;
    bw = -bw;
    bx = -bx;
    by = -by;
    bz = -bz;
  }
  double ka, kb;
  if (d > 0.9995) {
    ka = 1.0 - t;
    kb = t;
  } else {
    const double omega = std::acos(d);
    const double so = std::sin(omega);
    ka = std::sin((1.0 - t) * omega) / so;
    kb = std::sin(t * omega) / so;
  }
  double w = ka * a.w + kb * bw, x = ka * a.x + kb * bx, y = ka * a.y + kb * by,
         z = ka * a.z + kb * bz;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  Quat q;
  q.w = static_cast<float>(w / n);
  q.x = static_cast<float>(x / n);
  q.y = static_cast<float>(y / n);
  q.z = static_cast<float>(z / n);
  return q;
}

void slerp_axis_angle(const float a[3], const float b[3], float t, float out[3]) {
  quat_to_axis_angle(quat_slerp(axis_angle_to_quat(a), axis_angle_to_quat(b), t), out);
}

void yaw_to_matrix(float yaw, float r[9]) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  r[0] = c;
  r[1] = 0.0f;
  r[2] = s;
  r[3] = 0.0f;
  r[4] = 1.0f;
  r[5] = 0.0f;
  r[6] = -s;
  r[7] = 0.0f;
  r[8] = c;
}

float wrap_angle(float radians) {
  double a = std::fmod(double(radians), 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  if (a > kPi) a -= 2.0 * kPi;
  return static_cast<float>(a);
}

void rotation_between(const float from[3], const float to[3], float r[9]) {
  double f[3] = {from[0], from[1], from[2]};
  double t[3] = {to[0], to[1], to[2]};
  normalise(f);
  normalise(t);
  double v[3];
  cross(f, t, v);
  const double c = dot(f, t);
  if (c < -1.0 + 1e-9) {
    // Half turn about any axis perpendicular to `from`: R = 2 a a^T - I.
    double a[3];
    any_perpendicular(f, a);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        r[3 * i + j] = static_cast<float>(2.0 * a[i] * a[j] - (i == j ? 1.0 : 0.0));
      }
    }
    return;
  }
  // R = I + [v]_x + [v]_x^2 / (1 + c).
  const double k = 1.0 / (1.0 + c);
  const double vx = v[0], vy = v[1], vz = v[2];
  r[0] = static_cast<float>(1.0 - k * (vy * vy + vz * vz));
  r[1] = static_cast<float>(-vz + k * vx * vy);
  r[2] = static_cast<float>(vy + k * vx * vz);
  r[3] = static_cast<float>(vz + k * vx * vy);
  r[4] = static_cast<float>(1.0 - k * (vx * vx + vz * vz));
  r[5] = static_cast<float>(-vx + k * vy * vz);
  r[6] = static_cast<float>(-vy + k * vx * vz);
  r[7] = static_cast<float>(vx + k * vy * vz);
  r[8] = static_cast<float>(1.0 - k * (vx * vx + vy * vy));
}

float rotation_angle_between(const float a[9], const float b[9]) {
  float d[9];
  multiply_transposed_left(a, b, d);
  float aa[3];
  matrix_to_axis_angle(d, aa);
  return std::sqrt(aa[0] * aa[0] + aa[1] * aa[1] + aa[2] * aa[2]);
}

}  // namespace t2mx::motion
