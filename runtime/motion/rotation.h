// Rotation helpers shared by the motion representation, the rig and the data readers:
// axis-angle (Rodrigues) <-> matrix, 6D <-> matrix, quaternions and slerp, yaw about +Y.
// Conventions: right-handed, column vectors (v' = R v), matrices 3x3 row-major float[9]
// (R[3 * row + col]); quaternions (w, x, y, z), unit length. All functions are pure, work on
// caller memory, never allocate, and accept in == out aliasing only where stated.
#pragma once

namespace t2mx::motion {

// Unit quaternion (w, x, y, z).
struct Quat {
  float w = 1.0f, x = 0.0f, y = 0.0f, z = 0.0f;
};

// R = identity.
void set_identity(float rotation[9]);
// out = a * b (out may alias neither input).
void multiply(const float a[9], const float b[9], float out[9]);
// out = a^T * b (out may alias neither input).
void multiply_transposed_left(const float a[9], const float b[9], float out[9]);
// out = R v (out may alias v).
void rotate(const float rotation[9], const float v[3], float out[3]);
// out = R^T v (out may alias v).
void rotate_transposed(const float rotation[9], const float v[3], float out[3]);
// out = R^T (out may not alias R).
void transpose(const float rotation[9], float out[9]);

// Rodrigues: axis-angle (unit axis times angle in radians) -> rotation matrix. Uses the
// Taylor series below 1e-4 rad, so it is smooth through zero.
void axis_angle_to_matrix(const float axis_angle[3], float rotation[9]);
// Inverse of axis_angle_to_matrix: returns the axis-angle with angle in [0, pi]. Robust near 0
// (first-order) and near pi (axis from the symmetric part, sign from the skew part).
void matrix_to_axis_angle(const float rotation[9], float axis_angle[3]);

// 6D rotation (Zhou et al., HumanML3D): the first two COLUMNS of R, stored
// [R00, R10, R20, R01, R11, R21].
void matrix_to_rotation_6d(const float rotation[9], float rotation_6d[6]);
// Gram-Schmidt recovery: x = normalise(a), z = normalise(x cross b), y = z cross x; R = [x y z]
// (columns). Degenerate input (a ~ 0 or b parallel to a) falls back to a valid rotation.
void rotation_6d_to_matrix(const float rotation_6d[6], float rotation[9]);

// Quaternion <-> matrix; matrix_to_quat returns w >= 0.
void quat_to_matrix(const Quat& q, float rotation[9]);
Quat matrix_to_quat(const float rotation[9]);
Quat axis_angle_to_quat(const float axis_angle[3]);
void quat_to_axis_angle(const Quat& q, float axis_angle[3]);
Quat quat_multiply(const Quat& a, const Quat& b);
Quat quat_conjugate(const Quat& q);
// out = q v q^-1.
void quat_rotate(const Quat& q, const float v[3], float out[3]);
// Spherical linear interpolation along the shorter arc (t in [0, 1]); falls back to
// normalised lerp when the quaternions are nearly equal.
Quat quat_slerp(const Quat& a, const Quat& b, float t);
// Slerp of two axis-angle rotations, the form frame resamplers need.
void slerp_axis_angle(const float a[3], const float b[3], float t, float out[3]);

// Rotation by `yaw` radians about +Y: R = [[c, 0, s], [0, 1, 0], [-s, 0, c]], so +Z turns
// towards +X for positive yaw.
void yaw_to_matrix(float yaw, float rotation[9]);
// Wraps an angle to (-pi, pi].
float wrap_angle(float radians);

// The minimal rotation taking unit vector `from` onto unit vector `to`; antiparallel vectors
// give a half turn about an axis perpendicular to `from`.
void rotation_between(const float from[3], const float to[3], float rotation[9]);

// Angle of the rotation a^T b in radians (geodesic distance, in [0, pi]).
float rotation_angle_between(const float a[9], const float b[9]);

}  // namespace t2mx::motion
