// Shaped rest joints (see shaped_joints.h).
#include "runtime/rig/shaped_joints.h"

#include <cstddef>
#include <cstring>

#include "runtime/motion/skeleton.h"

namespace t2mx::rig {

void shaped_rest_joints(const Rig& rig, const float* betas, std::uint32_t num_betas,
                        float* out_joints) {
  const std::uint32_t components = rig.shape().num_components;
  const std::uint32_t used = num_betas < components ? num_betas : components;
  constexpr int kValues = motion::kNumJoints * 3;
  std::memcpy(out_joints, rig.template_joints(), kValues * sizeof(float));
  for (std::uint32_t k = 0; k < used; ++k) {
    const float* dirs = rig.joint_shape_dirs() + std::size_t{k} * kValues;
    for (int i = 0; i < kValues; ++i) out_joints[i] += betas[k] * dirs[i];
  }
}

}  // namespace t2mx::rig
