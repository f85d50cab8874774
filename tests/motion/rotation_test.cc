// Rotation helpers: Rodrigues both ways (random, near 0, near and at pi), 6D as matrix columns
// with Gram-Schmidt recovery, quaternions and slerp.
#include "runtime/motion/rotation.h"

#include "runtime/motion/body_feature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace t2mx::motion {
namespace {

constexpr float kPi = 3.14159265358979f;

void random_axis(std::mt19937* rng, float axis[3]) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  float len = 0.0f;
  do {
    for (int i = 0; i < 3; ++i) axis[i] = n(*rng);
    len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  } while (len < 1e-3f);
  for (int i = 0; i < 3; ++i) axis[i] /= len;
}

// Orthonormal with determinant +1.
void expect_rotation(const float r[9], float tol = 1e-5f) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const float d = r[i] * r[j] + r[3 + i] * r[3 + j] + r[6 + i] * r[6 + j];
      EXPECT_NEAR(d, i == j ? 1.0f : 0.0f, tol);
    }
  }
  const float det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                    r[2] * (r[3] * r[7] - r[4] * r[6]);
  EXPECT_NEAR(det, 1.0f, tol);
}

float matrix_distance(const float a[9], const float b[9]) {
  float m = 0.0f;
  for (int i = 0; i < 9; ++i) m = std::fmax(m, std::fabs(a[i] - b[i]));
  return m;
}

TEST(Rotation, RodriguesMatchesKnownQuarterTurnAboutZ) {
  const float aa[3] = {0.0f, 0.0f, kPi / 2};
  float r[9];
  axis_angle_to_matrix(aa, r);
  const float expected[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // x -> y
  EXPECT_LT(matrix_distance(r, expected), 1e-6f);
}

TEST(Rotation, AxisAngleRoundTripsOnRandomRotations) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> angle(0.0f, kPi - 1e-3f);
  for (int k = 0; k < 2000; ++k) {
    float axis[3];
    random_axis(&rng, axis);
    const float theta = angle(rng);
    const float aa[3] = {axis[0] * theta, axis[1] * theta, axis[2] * theta};
    float r[9], back[9], aa2[3];
    axis_angle_to_matrix(aa, r);
    expect_rotation(r);
    matrix_to_axis_angle(r, aa2);
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(aa2[i], aa[i], 2e-4f) << "k=" << k;
    axis_angle_to_matrix(aa2, back);
    ASSERT_LT(matrix_distance(r, back), 1e-5f);
  }
}

TEST(Rotation, AxisAngleIsRobustNearPi) {
  std::mt19937 rng(11);
  const float offsets[] = {0.0f, 1e-6f, 1e-5f, 1e-4f, 1e-3f, 1e-2f};
  for (float off : offsets) {
    for (int k = 0; k < 200; ++k) {
      float axis[3];
      random_axis(&rng, axis);
      const float theta = kPi - off;
      const float aa[3] = {axis[0] * theta, axis[1] * theta, axis[2] * theta};
      float r[9], aa2[3], back[9];
      axis_angle_to_matrix(aa, r);
      matrix_to_axis_angle(r, aa2);
      // The matrix must come back, and the angle stays at most pi.
      axis_angle_to_matrix(aa2, back);
      ASSERT_LT(matrix_distance(r, back), 2e-5f) << "off=" << off;
      const float len = std::sqrt(aa2[0] * aa2[0] + aa2[1] * aa2[1] + aa2[2] * aa2[2]);
      ASSERT_LE(len, kPi + 1e-5f);
      ASSERT_NEAR(len, theta, 1e-4f);
      // Away from exactly pi the axis sign is determined, and must be the original one.
      if (off >= 1e-3f) {
        for (int i = 0; i < 3; ++i) ASSERT_NEAR(aa2[i], aa[i], 1e-3f);
      }
    }
  }
}

TEST(Rotation, AxisAngleIsSmoothNearZero) {
  const float tiny[] = {0.0f, 1e-9f, 1e-7f, 1e-5f, 1e-3f};
  for (float t : tiny) {
    const float aa[3] = {t, -2.0f * t, 0.5f * t};
    float r[9], aa2[3];
    axis_angle_to_matrix(aa, r);
    expect_rotation(r);
    matrix_to_axis_angle(r, aa2);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(aa2[i], aa[i], 1e-7f + 1e-3f * t);
  }
}

TEST(Rotation, SixDIsTheFirstTwoColumns) {
  const float aa[3] = {0.3f, -0.7f, 1.1f};
  float r[9], d[6];
  axis_angle_to_matrix(aa, r);
  matrix_to_rotation_6d(r, d);
  EXPECT_EQ(d[0], r[0]);
  EXPECT_EQ(d[1], r[3]);
  EXPECT_EQ(d[2], r[6]);
  EXPECT_EQ(d[3], r[1]);
  EXPECT_EQ(d[4], r[4]);
  EXPECT_EQ(d[5], r[7]);
}

TEST(Rotation, SixDRoundTripsOnRandomRotationsIncludingNearPi) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> angle(0.0f, kPi);
  for (int k = 0; k < 2000; ++k) {
    float axis[3];
    random_axis(&rng, axis);
    const float theta = (k % 10 == 0) ? kPi - 1e-5f : angle(rng);
    const float aa[3] = {axis[0] * theta, axis[1] * theta, axis[2] * theta};
    float r[9], d[6], back[9];
    axis_angle_to_matrix(aa, r);
    matrix_to_rotation_6d(r, d);
    rotation_6d_to_matrix(d, back);
    ASSERT_LT(matrix_distance(r, back), 1e-5f);
  }
}

TEST(Rotation, SixDRecoveryOrthonormalisesNoisyInput) {
  // Gram-Schmidt: the first column keeps the direction of a; the second lies in span(a, b).
  const float d[6] = {2.0f, 0.1f, -0.3f, 0.4f, 1.5f, 0.2f};
  float r[9];
  rotation_6d_to_matrix(d, r);
  expect_rotation(r);
  const float na = std::sqrt(4.0f + 0.01f + 0.09f);
  EXPECT_NEAR(r[0], 2.0f / na, 1e-6f);
  EXPECT_NEAR(r[3], 0.1f / na, 1e-6f);
  EXPECT_NEAR(r[6], -0.3f / na, 1e-6f);
  // Third column is perpendicular to b.
  EXPECT_NEAR(r[2] * d[3] + r[5] * d[4] + r[8] * d[5], 0.0f, 1e-6f);
  // Degenerate input still gives a rotation.
  const float zero[6] = {0, 0, 0, 0, 0, 0};
  rotation_6d_to_matrix(zero, r);
  expect_rotation(r);
  const float parallel[6] = {0, 1, 0, 0, 2, 0};
  rotation_6d_to_matrix(parallel, r);
  expect_rotation(r);
}

TEST(Rotation, QuaternionMatrixRoundTripAndRotate) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> angle(0.0f, kPi);
  for (int k = 0; k < 500; ++k) {
    float axis[3];
    random_axis(&rng, axis);
    const float theta = angle(rng);
    const float aa[3] = {axis[0] * theta, axis[1] * theta, axis[2] * theta};
    float r[9], back[9];
    axis_angle_to_matrix(aa, r);
    const Quat q = axis_angle_to_quat(aa);
    quat_to_matrix(q, back);
    ASSERT_LT(matrix_distance(r, back), 1e-5f);
    const Quat q2 = matrix_to_quat(r);
    ASSERT_NEAR(std::fabs(q.w * q2.w + q.x * q2.x + q.y * q2.y + q.z * q2.z), 1.0f, 1e-5f);
    const float v[3] = {0.3f, -1.0f, 2.0f};
    float a[3], b[3];
    rotate(r, v, a);
    quat_rotate(q, v, b);
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(a[i], b[i], 1e-5f);
  }
}

TEST(Rotation, SlerpHalfwayIsHalfTheAngleAndTakesTheShorterArc) {
  const float a[3] = {0, 0, 0};
  const float b[3] = {0, 1.2f, 0};
  float mid[3];
  slerp_axis_angle(a, b, 0.5f, mid);
  EXPECT_NEAR(mid[1], 0.6f, 1e-6f);
  EXPECT_NEAR(mid[0], 0.0f, 1e-7f);
  // 170 and -170 degrees about Y: the short way passes through 180, not 0.
  const float c[3] = {0, 170.0f * kPi / 180.0f, 0};
  const float d[3] = {0, -170.0f * kPi / 180.0f, 0};
  slerp_axis_angle(c, d, 0.5f, mid);
  EXPECT_NEAR(std::fabs(mid[1]), kPi, 1e-4f);
  // End points are reproduced.
  slerp_axis_angle(c, d, 0.0f, mid);
  EXPECT_NEAR(mid[1], c[1], 1e-5f);
}

TEST(Rotation, YawTurnsPlusZTowardsPlusX) {
  float r[9];
  yaw_to_matrix(kPi / 2, r);
  const float z[3] = {0, 0, 1};
  float out[3];
  rotate(r, z, out);
  EXPECT_NEAR(out[0], 1.0f, 1e-6f);
  EXPECT_NEAR(out[2], 0.0f, 1e-6f);
  EXPECT_NEAR(wrap_angle(3.5f * kPi), -0.5f * kPi, 1e-5f);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-5f);
}

TEST(Rotation, RotationBetweenHandlesParallelAndAntiparallel) {
  const float from[3] = {0, -1, 0};
  const float cases[][3] = {{0, -1, 0}, {0, 1, 0}, {1, 0, 0}, {0.3f, -0.2f, 0.9f}};
  for (const auto& to_raw : cases) {
    float r[9], out[3];
    rotation_between(from, to_raw, r);
    expect_rotation(r);
    rotate(r, from, out);
    const float n =
        std::sqrt(to_raw[0] * to_raw[0] + to_raw[1] * to_raw[1] + to_raw[2] * to_raw[2]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(out[i], to_raw[i] / n, 1e-6f);
  }
}

TEST(Heading, YawOfTheRootSurvivesLyingDownAndCartwheels) {
  // heading_yaw lives with the body feature; checked here beside the other rotation facts.
  for (float yaw : {0.0f, 0.8f, -2.5f, 3.1f}) {
    float ry[9];
    yaw_to_matrix(yaw, ry);
    for (int axis = 0; axis < 3; ++axis) {
      // Upright, pitched 90 degrees (lying on the back), rolled 90 degrees (cartwheel).
      float aa[3] = {0.0f, 0.0f, 0.0f};
      if (axis == 1) aa[0] = -kPi / 2;
      if (axis == 2) aa[2] = kPi / 2;
      float tilt[9], r[9];
      axis_angle_to_matrix(aa, tilt);
      multiply(ry, tilt, r);
      EXPECT_NEAR(heading_yaw(r), yaw, 1e-5f) << yaw << " axis " << axis;
    }
  }
}

}  // namespace
}  // namespace t2mx::motion
