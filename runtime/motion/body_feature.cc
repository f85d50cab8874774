// Per-frame body feature (see body_feature.h and feature_layout.h for the layout).
#include "runtime/motion/body_feature.h"

#include <cmath>

#include "runtime/motion/rotation.h"

namespace t2mx::motion {

float heading_yaw(const float r[9]) {
  // R e_z = column 2; R e_x = column 0; (R e_x) x e_y = (-l_z, 0, l_x).
  const float dir_x = r[2] - r[6];
  const float dir_z = r[8] + r[0];
  if (dir_x * dir_x + dir_z * dir_z < 1e-12f) return 0.0f;
  return std::atan2(dir_x, dir_z);
}

void encode_body_frame(const BodyFrameJoints& now, const BodyFrameJoints& next,
                       float body[kBodyFeatureDim]) {
  // World -> heading frame of each frame: the inverse yaw (HumanML3D's r_rot).
  float to_heading_now[9], to_heading_next[9];
  yaw_to_matrix(-now.heading, to_heading_now);
  yaw_to_matrix(-next.heading, to_heading_next);
  const float* root_now = now.positions[0];
  const float* root_next = next.positions[0];

  float* root = body + kBodyRootSegment.offset;
  root[kRootYawStep] = -0.5f * wrap_angle(next.heading - now.heading);
  const float root_step[3] = {root_next[0] - root_now[0], root_next[1] - root_now[1],
                              root_next[2] - root_now[2]};
  float root_step_heading[3];
  rotate(to_heading_next, root_step, root_step_heading);  // HumanML3D uses r_rot[t + 1] here
  root[kRootVelocityX] = root_step_heading[0];
  root[kRootVelocityZ] = root_step_heading[2];
  root[kRootHeight] = root_now[1];

  float* positions = body + kBodyPositionsSegment.offset;
  float* velocities = body + kBodyVelocitiesSegment.offset;
  float* rotations = body + kBodyRotationsSegment.offset;
  for (int j = 1; j < kBodyFeatureJoints; ++j) {
    const float* p = now.positions[j];
    const float relative[3] = {p[0] - root_now[0], p[1], p[2] - root_now[2]};
    rotate(to_heading_now, relative, positions + 3 * (j - 1));
    const float* q = next.positions[j];
    const float step[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    rotate(to_heading_now, step, velocities + 3 * (j - 1));  // HumanML3D uses r_rot[t] here
    matrix_to_rotation_6d(now.local_rotations[j], rotations + 6 * (j - 1));
  }

  float* contacts = body + kBodyContactsSegment.offset;
  for (int c = 0; c < 4; ++c) {
    const float* p = now.positions[kFootContactJoints[c]];
    const float* q = next.positions[kFootContactJoints[c]];
    const float dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
    contacts[c] = (dx * dx + dy * dy + dz * dz < kFootContactThreshold) ? 1.0f : 0.0f;
  }
}

}  // namespace t2mx::motion
