// Plausibility of generated motion over thousands of sequences: joint limits, feet on the floor
// whenever the body is not in a jump's flight, no slipping stance foot, human root speeds, no
// frame-to-frame joint jumps, and locomotion whose speed matches its stride.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "runtime/motion/rotation.h"
#include "tests/synth/synth_test_support.h"
#include "training/data/synth/joint_limits.h"
#include "training/data/synth/motion_renderer.h"
#include "training/data/synth/synth_generator.h"

namespace t2mx::synth {
namespace {

using motion::kNumJoints;

constexpr float kFloorTolerance = 0.01f;       // metres, clean subsets
constexpr float kNoisyFloorTolerance = 0.06f;  // metres, the jittery subset
constexpr float kMaxRootSpeed = 6.0f;          // m/s (a fast run; our run tops ~4 m/s)
constexpr float kMaxJointStep = 0.45f;  // metres per frame (13.5 m/s: a kicking or sprinting foot)
constexpr float kLimitSlack = 1e-4f;    // radians
constexpr int kSequences = testing::scaled_count(2000);

struct Report {
  int frames = 0;
  float worst_limit = 0.0f, worst_floor = 0.0f, worst_speed = 0.0f, worst_step = 0.0f;
  float worst_slip = 0.0f, worst_tilt = 0.0f;
};

bool inside_jump(const SynthSample& s, int frame) {
  for (const SynthLabel& l : s.labels) {
    if (l.part == Part::kBody && l.body() == BodyAction::kJump && l.start_frame <= frame &&
        frame < l.end_frame) {
      return true;
    }
  }
  return false;
}

float tilt_of(const motion::SmplxFrame& frame) {
  float r[9];
  motion::axis_angle_to_matrix(frame.global_orient, r);
  return std::acos(std::clamp(r[4], -1.0f, 1.0f));  // angle of the root's up axis to +Y
}

void check(const SynthSample& s, const motion::Skeleton& skeleton, float floor_tolerance,
           bool check_slip, Report* report) {
  const float contact = floor_contact_height(skeleton);
  const std::vector<motion::SmplxFrame>& frames = s.sequence.frames;
  float previous[kNumJoints][3];
  int previous_lowest = -1;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    float worst = 0.0f;
    const int joint = first_joint_outside_limits(frames[f], kLimitSlack, &worst);
    EXPECT_LT(joint, 0) << s.id << " frame " << f << " joint " << joint << " outside by " << worst;
    report->worst_limit = std::max(report->worst_limit, worst);
    const float tilt = tilt_of(frames[f]);
    EXPECT_LE(tilt, kRootTiltLimit) << s.id << " frame " << f;
    report->worst_tilt = std::max(report->worst_tilt, tilt);

    float p[kNumJoints][3];
    testing::frame_positions(skeleton, frames[f], p);
    int lowest = kFootJoints[0];
    for (int j : kFootJoints) {
      if (p[j][1] < p[lowest][1]) lowest = j;
    }
    const bool grounded = s.airborne[f] == 0;
    if (grounded) {
      const float off = std::fabs(p[lowest][1] - contact);
      EXPECT_LE(off, floor_tolerance)
          << s.id << " frame " << f << ": lowest foot " << off << " m from the floor";
      report->worst_floor = std::max(report->worst_floor, off);
    } else {
      EXPECT_TRUE(inside_jump(s, static_cast<int>(f))) << s.id << " airborne outside a jump";
    }
    if (f > 0) {
      const float dx = p[0][0] - previous[0][0], dy = p[0][1] - previous[0][1],
                  dz = p[0][2] - previous[0][2];
      const float speed = std::sqrt(dx * dx + dy * dy + dz * dz) * s.sequence.fps;
      EXPECT_LE(speed, kMaxRootSpeed) << s.id << " frame " << f;
      report->worst_speed = std::max(report->worst_speed, speed);
      for (int j = 0; j < kNumJoints; ++j) {
        float d2 = 0.0f;
        for (int k = 0; k < 3; ++k) d2 += (p[j][k] - previous[j][k]) * (p[j][k] - previous[j][k]);
        const float step = std::sqrt(d2);
        EXPECT_LE(step, kMaxJointStep) << s.id << " frame " << f << " joint " << j;
        report->worst_step = std::max(report->worst_step, step);
      }
      // A stance foot that stays the lowest does not slide on the floor.
      if (check_slip && grounded && s.airborne[f - 1] == 0 && lowest == previous_lowest) {
        const float sx = p[lowest][0] - previous[lowest][0],
                    sz = p[lowest][2] - previous[lowest][2];
        const float slip = std::sqrt(sx * sx + sz * sz);
        EXPECT_LE(slip, 0.002f) << s.id << " frame " << f;
        report->worst_slip = std::max(report->worst_slip, slip);
      }
    }
    std::copy(&p[0][0], &p[0][0] + kNumJoints * 3, &previous[0][0]);
    previous_lowest = lowest;
    ++report->frames;
  }
}

TEST(SynthPlausibility, CleanSequencesRespectLimitsFloorAndSpeed) {
  SynthOptions options;
  options.seed = 2024;
  options.subsets = {SynthSubset::kBodyHighQuality, SynthSubset::kBodyHandHighQuality,
                     SynthSubset::kFaceOnly};
  Report report;
  for (const SynthSample& s : generate_samples(options, 0, kSequences, 2)) {
    check(s, options.skeleton, kFloorTolerance, true, &report);
    if (::testing::Test::HasFailure()) break;
  }
  RecordProperty("frames", report.frames);
  std::printf(
      "clean: %d frames; worst limit excess %.5f rad, floor %.4f m, root speed %.2f m/s, "
      "joint step %.3f m, slip %.4f m, tilt %.3f rad\n",
      report.frames, report.worst_limit, report.worst_floor, report.worst_speed, report.worst_step,
      report.worst_slip, report.worst_tilt);
  EXPECT_GT(report.frames, kSequences * 60);
}

TEST(SynthPlausibility, JitterySequencesStayInLimitsAndNearTheFloor) {
  SynthOptions options;
  options.seed = 77;
  options.subsets = {SynthSubset::kWholeBodyLowerQuality};
  Report report;
  for (const SynthSample& s : generate_samples(options, 0, kSequences / 2, 2)) {
    check(s, options.skeleton, kNoisyFloorTolerance, false, &report);
    if (::testing::Test::HasFailure()) break;
  }
  std::printf("jittery: %d frames; worst floor %.4f m, root speed %.2f m/s, joint step %.3f m\n",
              report.frames, report.worst_floor, report.worst_speed, report.worst_step);
}

// Mean horizontal root speed (m/s) over the middle half of a label (past the ramps in and
// out), and the net displacement along the initial heading over the whole label.
void root_motion(const SynthSample& s, const SynthLabel& l, float* speed, float* forward) {
  const motion::SmplxFrame& a = s.sequence.frames[l.start_frame];
  const motion::SmplxFrame& b = s.sequence.frames[l.end_frame - 1];
  const int length = l.end_frame - l.start_frame;
  const int begin = l.start_frame + length / 4, end = l.end_frame - length / 4;
  float distance = 0.0f;
  for (int f = begin + 1; f < end; ++f) {
    const float* p = s.sequence.frames[f].translation;
    const float* q = s.sequence.frames[f - 1].translation;
    distance += std::hypot(p[0] - q[0], p[2] - q[2]);
  }
  *speed = distance * s.sequence.fps / (end - begin - 1);
  float r[9];
  motion::axis_angle_to_matrix(a.global_orient, r);
  const float heading[2] = {r[2], r[8]};  // the root's +Z axis, horizontal part
  *forward = (b.translation[0] - a.translation[0]) * heading[0] +
             (b.translation[2] - a.translation[2]) * heading[1];
}

TEST(SynthPlausibility, LocomotionSpeedFollowsTheStride) {
  SynthOptions options;
  options.seed = 5;
  options.subsets = {SynthSubset::kBodyHighQuality};
  int walks = 0, runs = 0, backs = 0;
  for (const SynthSample& s : generate_samples(options, 0, testing::scaled_count(600), 2)) {
    for (const SynthLabel& l : s.labels) {
      float speed = 0.0f, forward = 0.0f;
      if (l.part != Part::kBody) continue;
      switch (l.body()) {
        case BodyAction::kWalkForward:
          root_motion(s, l, &speed, &forward);
          EXPECT_GT(speed, 0.5f) << s.id;
          EXPECT_LT(speed, 2.0f) << s.id;
          EXPECT_GT(forward, 0.5f) << s.id;
          ++walks;
          break;
        case BodyAction::kRun:
          root_motion(s, l, &speed, &forward);
          EXPECT_GT(speed, 1.5f) << s.id;
          EXPECT_LT(speed, 4.5f) << s.id;
          ++runs;
          break;
        case BodyAction::kWalkBackward:
          root_motion(s, l, &speed, &forward);
          EXPECT_LT(forward, -0.3f) << s.id;
          ++backs;
          break;
        default:
          break;
      }
    }
  }
  EXPECT_GT(walks, 2);
  EXPECT_GT(runs, 2);
  EXPECT_GT(backs, 2);
}

TEST(SynthPlausibility, TurnsChangeTheHeading) {
  SynthOptions options;
  options.seed = 9;
  options.subsets = {SynthSubset::kBodyHighQuality};
  int turns = 0;
  for (const SynthSample& s : generate_samples(options, 0, testing::scaled_count(600), 2)) {
    for (const SynthLabel& l : s.labels) {
      if (l.part != Part::kBody) continue;
      const BodyAction a = l.body();
      if (a != BodyAction::kTurnLeft && a != BodyAction::kTurnRight &&
          a != BodyAction::kTurnAround) {
        continue;
      }
      float r0[9], r1[9];
      motion::axis_angle_to_matrix(s.sequence.frames[l.start_frame].global_orient, r0);
      motion::axis_angle_to_matrix(s.sequence.frames[l.end_frame - 1].global_orient, r1);
      const float yaw0 = std::atan2(r0[2], r0[8]), yaw1 = std::atan2(r1[2], r1[8]);
      const float turned = motion::wrap_angle(yaw1 - yaw0);
      if (a == BodyAction::kTurnLeft) {
        EXPECT_GT(turned, 1.0f) << s.id;
      } else if (a == BodyAction::kTurnRight) {
        EXPECT_LT(turned, -1.0f) << s.id;
      } else {
        EXPECT_GT(std::fabs(turned), 2.8f) << s.id;
      }
      ++turns;
    }
  }
  EXPECT_GT(turns, 4);
}

}  // namespace
}  // namespace t2mx::synth
