// Fuzz target: the BVH reader (tokens, hierarchy, channels, MOTION values, the size, joint and
// frame limits of bvh.h) and the SMPL-X reading of an accepted file.
#include <cstddef>
#include <cstdint>

#include "runtime/export/bvh.h"
#include "runtime/export/smplx_motion_files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  t2mx::Result<t2mx::exporter::BvhMotion> bvh =
      t2mx::exporter::parse_bvh(reinterpret_cast<const char*>(data), size, "fuzz.bvh");
  if (!bvh.ok()) return 0;
  if (bvh->num_frames > 0 && !bvh->joints.empty()) {
    float r[9], t[3];
    const t2mx::exporter::BvhChannelLayout layout = t2mx::exporter::bvh_channel_layout(*bvh);
    const int last = static_cast<int>(bvh->joints.size()) - 1;
    t2mx::exporter::bvh_local_rotation(*bvh, layout, bvh->num_frames - 1, last, r);
    t2mx::exporter::bvh_local_translation(*bvh, layout, bvh->num_frames - 1, last, t);
  }
  (void)t2mx::exporter::smplx_from_bvh(*bvh, 1.0f, "fuzz.bvh");
  return 0;
}
