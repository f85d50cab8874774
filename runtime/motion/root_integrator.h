// The root of a HumanML3D-style feature, integrated one frame at a time: HumanML3D's
// `recover_root_rot_pos` (accumulate the half-angle yaw steps, turn each XZ step from the next
// frame's heading frame into the world, sum) as a small streaming state. Used by the
// MotionAssembler (T2M-X body features) and by recover_from_ric (HumanML3D 263), whose root
// channels mean the same thing. No heap; copyable.
#pragma once

namespace t2mx::motion {

class RootIntegrator {
 public:
  // Back to the origin, facing +Z.
  void reset() { *this = RootIntegrator(); }

  // The current frame's heading (yaw about +Y, radians; HumanML3D's r_rot is its inverse) and
  // root X, Z in the world.
  float heading() const { return -2.0f * half_yaw_; }
  float x() const { return x_; }
  float z() const { return z_; }

  // Moves to the next frame using the current frame's root channels: [0] the half-angle yaw
  // step (minus half the heading change), [1], [2] the X, Z step in the next heading frame.
  // ([3], the height, is read directly by the caller.)
  void advance(const float root_channels[4]);

 private:
  float half_yaw_ = 0.0f;  // HumanML3D's r_rot_ang
  float x_ = 0.0f;
  float z_ = 0.0f;
};

}  // namespace t2mx::motion
