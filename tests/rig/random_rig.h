// Random test rigs with SMPL-X's 55-joint tree, in both forms the rig tests need: the dense
// double-precision arrays the reference forward pass reads, and the same values converted to a
// .t2mxrig (through the converter's own layout functions) loaded by the runtime.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "runtime/rig/rig.h"
#include "runtime/rig/rig_builder.h"
#include "tests/rig/smplx_reference.h"

namespace t2mx::rig::testing {

struct RandomRigOptions {
  int num_vertices = 240;
  int num_shape = 6;
  int num_expression = 4;
  bool with_correctives = true;
  bool correctives_fp16 = false;
  // Correctives on every vertex for every joint (as a dense SMPL-X posedirs), instead of only
  // where the vertex is skinned to the joint.
  bool dense_correctives = false;
  unsigned seed = 7;
};

// The dense rig (float values widened to double) and the RigSource made from the same floats.
struct RandomRig {
  DenseRig dense;
  RigSource source;
};
RandomRig make_random_rig(const RandomRigOptions& options);

// Rounds every posedirs value of `dense` to binary16 and back (what an fp16 rig stores).
void round_posedirs_to_half(DenseRig* dense);

// Bytes copied into 64-byte aligned memory, as a mapped file would be.
class AlignedBytes {
 public:
  explicit AlignedBytes(const std::vector<std::uint8_t>& bytes, std::size_t shift = 0);
  const std::uint8_t* data() const { return data_; }
  std::uint8_t* data() { return data_; }
  std::size_t size() const { return size_; }

 private:
  std::unique_ptr<std::uint8_t[]> storage_;
  std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

// A loaded rig with the bytes it views.
struct LoadedRig {
  std::unique_ptr<AlignedBytes> bytes;
  std::unique_ptr<Rig> rig;
};
LoadedRig load_rig(const RigSource& source);

// Random SMPL-X parameters: 55 x 3 axis-angles with angles up to `max_angle`.
std::vector<float> random_full_pose(unsigned seed, float max_angle);
std::vector<float> random_coefficients(unsigned seed, int count, float scale);

// max(worst, value) where a NaN value wins and stays (so a NaN output fails a tolerance check
// rather than vanishing in std::fmax).
inline double worse_of(double worst, double value) {
  if (worst != worst) return worst;
  return (value != value || value > worst) ? value : worst;
}

}  // namespace t2mx::rig::testing
