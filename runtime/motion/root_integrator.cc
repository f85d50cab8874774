// RootIntegrator (see root_integrator.h).
#include "runtime/motion/root_integrator.h"

#include "runtime/motion/rotation.h"

namespace t2mx::motion {

void RootIntegrator::advance(const float root[4]) {
  half_yaw_ += root[0];
  // qrot(qinv(r_rot_quat[t + 1]), step): from the next heading frame into the world.
  float to_world[9];
  yaw_to_matrix(heading(), to_world);
  const float step[3] = {root[1], 0.0f, root[2]};
  float step_world[3];
  rotate(to_world, step, step_world);
  x_ += step_world[0];
  z_ += step_world[2];
}

}  // namespace t2mx::motion
