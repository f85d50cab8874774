// Fuzz target: the .t2mxrig loader (flatbuffers Verifier, invariants, file_size, the joint
// regression it does at load). An accepted rig is driven for one frame with a fixed pose,
// skinning included, so a rig that verifies but indexes past its arrays shows here.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "runtime/rig/rig.h"
#include "runtime/rig/rig_driver.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const t2mx::fuzz::AlignedInput input(data, size);
  t2mx::Result<t2mx::rig::Rig> rig = t2mx::rig::Rig::from_bytes(input.data(), input.size());
  if (!rig.ok()) return 0;
  const t2mx::rig::RigDriverOptions options;
  const std::size_t bytes = t2mx::rig::RigDriver::workspace_bytes(*rig, options);
  const std::size_t padded = (bytes / 64 + 1) * 64;
  void* workspace = std::aligned_alloc(64, padded);
  t2mx::Result<t2mx::rig::RigDriver> driver =
      t2mx::rig::RigDriver::create(*rig, options, workspace, bytes);
  if (driver.ok()) {
    float pose[t2mx::motion::kNumJoints * 3];
    for (int i = 0; i < t2mx::motion::kNumJoints * 3; ++i) pose[i] = 0.1f * (i % 7) - 0.3f;
    const float expression[10] = {0.5f, -0.5f, 0.25f};
    const float betas[10] = {1.0f, -1.0f, 0.5f};
    (void)driver->set_shape(betas, 10);
    t2mx::rig::RigFrame frame;
    frame.full_pose = pose;
    frame.expression = expression;
    frame.num_expression = 10;
    t2mx::rig::RigJoints joints;
    std::vector<float> vertices(t2mx::rig::RigDriver::vertex_floats(*rig, options));
    (void)driver->pose(frame, &joints, vertices.data(), vertices.size());
  }
  std::free(workspace);
  return 0;
}
