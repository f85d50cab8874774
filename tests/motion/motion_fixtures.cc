// Motion fixtures (see motion_fixtures.h).
#include "tests/motion/motion_fixtures.h"

#include <cmath>
#include <random>

#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/rotation.h"

namespace t2mx::motion::testing {
namespace {

constexpr float kPi = 3.14159265f;

void set(Skeleton* s, int joint, float x, float y, float z) {
  s->rest_joints[joint][0] = x;
  s->rest_joints[joint][1] = y;
  s->rest_joints[joint][2] = z;
}

// Left joint and the right joint mirrored (x -> -x).
void set_pair(Skeleton* s, int left, int right, float x, float y, float z) {
  set(s, left, x, y, z);
  set(s, right, -x, y, z);
}

// R = Rz(rz) * Ry(ry) * Rx(rx) as axis-angle.
void euler_to_axis_angle(float rx, float ry, float rz, float out[3]) {
  float ax[3] = {rx, 0, 0}, ay[3] = {0, ry, 0}, az[3] = {0, 0, rz};
  float mx[9], my[9], mz[9], t[9], r[9];
  axis_angle_to_matrix(ax, mx);
  axis_angle_to_matrix(ay, my);
  axis_angle_to_matrix(az, mz);
  multiply(my, mx, t);
  multiply(mz, t, r);
  matrix_to_axis_angle(r, out);
}

struct Phases {
  float heading0, x0, z0;    // initial heading and position
  float gait, turn, crouch;  // phase offsets
  float expression[kDefaultExpression];
};

Phases phases_for(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> angle(-kPi, kPi);
  std::uniform_real_distribution<float> place(-3.0f, 3.0f);
  Phases p;
  p.heading0 = angle(rng);
  p.x0 = place(rng);
  p.z0 = place(rng);
  p.gait = angle(rng);
  p.turn = angle(rng);
  p.crouch = angle(rng);
  for (float& e : p.expression) e = angle(rng) / kPi;  // [-1, 1]
  return p;
}

}  // namespace

Skeleton make_test_skeleton() {
  Skeleton s{};
  set(&s, 0, 0.0f, 0.95f, 0.0f);
  set_pair(&s, 1, 2, 0.09f, 0.87f, -0.01f);    // hips
  set(&s, 3, 0.0f, 1.06f, -0.02f);             // spine1
  set_pair(&s, 4, 5, 0.10f, 0.49f, 0.01f);     // knees
  set(&s, 6, 0.0f, 1.19f, 0.0f);               // spine2
  set_pair(&s, 7, 8, 0.09f, 0.08f, -0.03f);    // ankles
  set(&s, 9, 0.0f, 1.25f, 0.01f);              // spine3
  set_pair(&s, 10, 11, 0.11f, 0.02f, 0.10f);   // feet
  set(&s, 12, 0.0f, 1.47f, -0.01f);            // neck
  set_pair(&s, 13, 14, 0.07f, 1.38f, 0.0f);    // collars
  set(&s, 15, 0.0f, 1.58f, 0.03f);             // head
  set_pair(&s, 16, 17, 0.18f, 1.40f, -0.01f);  // shoulders
  set_pair(&s, 18, 19, 0.44f, 1.39f, -0.03f);  // elbows
  set_pair(&s, 20, 21, 0.70f, 1.39f, -0.02f);  // wrists
  set(&s, 22, 0.0f, 1.55f, 0.06f);             // jaw
  set_pair(&s, 23, 24, 0.03f, 1.64f, 0.09f);   // eyes
  // Fingers of the left hand (index, middle, pinky, ring: three joints along +X; thumb
  // forward and down), the right hand mirrored.
  const float base[5][3] = {{0.79f, 1.39f, 0.03f},
                            {0.80f, 1.39f, 0.005f},
                            {0.77f, 1.38f, -0.05f},
                            {0.79f, 1.385f, -0.025f},
                            {0.73f, 1.37f, 0.04f}};
  const float step[5][3] = {{0.035f, 0.0f, 0.0f},
                            {0.037f, 0.0f, 0.0f},
                            {0.025f, 0.0f, -0.003f},
                            {0.032f, 0.0f, -0.002f},
                            {0.025f, -0.008f, 0.025f}};
  for (int f = 0; f < 5; ++f) {
    for (int k = 0; k < 3; ++k) {
      const float x = base[f][0] + k * step[f][0];
      const float y = base[f][1] + k * step[f][1];
      const float z = base[f][2] + k * step[f][2];
      set_pair(&s, kLeftHandFirstJoint + 3 * f + k, kRightHandFirstJoint + 3 * f + k, x, y, z);
    }
  }
  return s;
}

SmplxFrame motion_frame_at(const MotionRecipe& r, float s, std::uint32_t seed) {
  const Phases ph = phases_for(seed);
  SmplxFrame f;
  // Heading: psi(s) = psi0 + integral of turn_rate * sin(0.5 s + turn).
  const float heading =
      ph.heading0 + r.turn_rate * 2.0f * (std::cos(ph.turn) - std::cos(0.5f * s + ph.turn));
  // Position: integrated numerically along the heading (fine steps, deterministic).
  float x = ph.x0, z = ph.z0;
  const int steps = static_cast<int>(s * 200.0f);
  for (int i = 0; i < steps; ++i) {
    const float si = (i + 0.5f) / 200.0f;
    const float hi =
        ph.heading0 + r.turn_rate * 2.0f * (std::cos(ph.turn) - std::cos(0.5f * si + ph.turn));
    x += r.walk_speed * std::sin(hi) / 200.0f;
    z += r.walk_speed * std::cos(hi) / 200.0f;
  }
  const float gait = 2.0f * kPi * 0.9f * s + ph.gait;
  const float crouch = r.crouch * 0.5f * (1.0f - std::cos(2.0f * kPi * s / 3.0f + ph.crouch));

  // Root: heading * pitch * roll; height bobs with the gait and drops with the crouch.
  {
    const float pitch = r.lean * std::sin(0.7f * s) + 0.3f * crouch;
    const float roll = r.lean * 0.5f * std::sin(gait);
    float ry[9], rx[9], rz[9], t[9], m[9];
    yaw_to_matrix(heading, ry);
    const float ax[3] = {pitch, 0, 0}, az[3] = {0, 0, roll};
    axis_angle_to_matrix(ax, rx);
    axis_angle_to_matrix(az, rz);
    multiply(rx, rz, t);
    multiply(ry, t, m);
    matrix_to_axis_angle(m, f.global_orient);
  }
  f.translation[0] = x;
  f.translation[1] = 0.02f * std::cos(2.0f * gait) - 0.35f * crouch;
  f.translation[2] = z;

  auto body = [&](int joint) { return f.body_pose[joint - 1]; };
  for (int side = 0; side < 2; ++side) {
    const float sign = side == 0 ? 1.0f : -1.0f;  // left, right
    const float g = gait + side * kPi;
    const int hip = 1 + side, knee = 4 + side, ankle = 7 + side, foot = 10 + side;
    const int collar = 13 + side, shoulder = 16 + side, elbow = 18 + side, wrist = 20 + side;
    euler_to_axis_angle(-0.45f * std::sin(g) - 1.1f * crouch, 0.1f * sign * std::sin(0.3f * s),
                        0.08f * sign, body(hip));
    euler_to_axis_angle(0.6f * (0.5f + 0.5f * std::cos(g)) + 1.9f * crouch, 0.0f, 0.0f, body(knee));
    euler_to_axis_angle(0.2f * std::sin(g + 0.5f) - 0.6f * crouch, 0.05f * sign, 0.0f, body(ankle));
    euler_to_axis_angle(0.15f * std::sin(g + 1.0f), 0.0f, 0.0f, body(foot));
    euler_to_axis_angle(0.0f, 0.05f * sign, 0.05f * sign * std::sin(0.5f * s), body(collar));
    euler_to_axis_angle(r.arm_swing * std::sin(g + kPi), 0.1f * std::sin(0.4f * s),
                        -sign * (1.2f + 0.15f * std::sin(0.6f * s)), body(shoulder));
    euler_to_axis_angle(0.0f, -sign * (0.4f + 0.6f * (0.5f + 0.5f * std::sin(0.8f * s))), 0.0f,
                        body(elbow));
    euler_to_axis_angle(0.2f * std::sin(s), 0.1f * std::cos(s), 0.15f * std::sin(0.7f * s),
                        body(wrist));
    // Fingers: curl about -Z (left) / +Z (right); the thumb about the forward axis.
    float(*hand)[3] = side == 0 ? f.left_hand_pose : f.right_hand_pose;
    for (int finger = 0; finger < 5; ++finger) {
      for (int k = 0; k < 3; ++k) {
        const float curl =
            r.finger_curl * (0.5f + 0.5f * std::sin(1.3f * s + finger + side)) * (1.0f - 0.2f * k);
        if (finger == 4) {
          euler_to_axis_angle(0.5f * curl, 0.0f, 0.0f, hand[3 * finger + k]);
        } else {
          euler_to_axis_angle(0.0f, 0.05f * (finger - 1.5f), -sign * curl, hand[3 * finger + k]);
        }
      }
    }
  }
  euler_to_axis_angle(0.1f * std::sin(0.7f * s) + 0.15f * crouch,
                      r.spine_twist * 0.08f * std::sin(0.5f * s), 0.05f * std::cos(0.6f * s),
                      body(3));
  euler_to_axis_angle(0.05f * std::sin(0.9f * s), r.spine_twist * 0.1f * std::sin(0.5f * s), 0.0f,
                      body(6));
  euler_to_axis_angle(0.05f, r.spine_twist * 0.05f * std::cos(0.5f * s),
                      r.spine_twist * 0.04f * std::sin(0.4f * s), body(9));
  euler_to_axis_angle(0.1f * std::sin(0.6f * s), 0.2f * std::sin(0.3f * s), 0.0f, body(12));
  euler_to_axis_angle(-0.1f * std::sin(0.6f * s), 0.3f * std::sin(0.35f * s), 0.05f * std::sin(s),
                      body(15));
  if (r.face) {
    euler_to_axis_angle(0.17f * (1.0f + std::sin(3.0f * s)), 0.0f, 0.02f * std::sin(s), f.jaw_pose);
    euler_to_axis_angle(0.1f * std::sin(s), 0.2f * std::sin(0.8f * s), 0.0f, f.left_eye_pose);
    euler_to_axis_angle(0.1f * std::sin(s), 0.2f * std::sin(0.8f * s), 0.0f, f.right_eye_pose);
    for (int i = 0; i < kDefaultExpression; ++i) {
      f.expression[i] = ph.expression[i] * (0.6f + 0.4f * std::sin(1.7f * s + i));
    }
  }
  return f;
}

SmplxSequence make_motion(const MotionRecipe& recipe, int frames, float fps, std::uint32_t seed) {
  SmplxSequence seq;
  seq.fps = fps;
  seq.num_expression = kDefaultExpression;
  seq.betas.assign(10, 0.0f);
  seq.frames.resize(static_cast<size_t>(frames));
  for (int t = 0; t < frames; ++t) seq.frames[t] = motion_frame_at(recipe, t / fps, seed);
  return seq;
}

void pose_positions(const Skeleton& skeleton, const SmplxFrame& frame,
                    float positions[kNumJoints][3], float local[kNumJoints][9]) {
  float pose[kNumJoints][3];
  frame_to_full_pose(frame, pose);
  pose_to_local_rotations(pose, local);
  float world[kNumJoints][9];
  forward_kinematics(skeleton, local, frame.translation, world, positions);
}

}  // namespace t2mx::motion::testing
