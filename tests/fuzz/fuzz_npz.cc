// Fuzz target: the .npz reader over the zip reader (central directory, zip64, stored and deflate
// members, CRC-32, the limits of zip_archive.h), reading every member and then only the SMPL-X
// motion keys, and the motion readers (AMASS, t2mx) on what it returns. The limits are cut
// to 64 MiB so one input can never pass libFuzzer's memory limit.
#include <cstddef>
#include <cstdint>

#include "runtime/export/npz.h"
#include "runtime/export/smplx_motion_files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  t2mx::exporter::NpzReadOptions all;
  all.limits.max_inflated_member_bytes = 64u << 20;
  all.limits.max_inflated_total_bytes = 64u << 20;
  (void)t2mx::exporter::parse_npz(data, size, "fuzz.npz", all);
  t2mx::exporter::NpzReadOptions motion = all;
  motion.keys = t2mx::exporter::smplx_motion_keys();
  t2mx::Result<t2mx::exporter::NpzArchive> archive =
      t2mx::exporter::parse_npz(data, size, "fuzz.npz", motion);
  if (!archive.ok()) return 0;
  const float pelvis[3] = {0.0f, 1.0f, 0.0f};
  (void)t2mx::exporter::amass_from_npz(*archive, pelvis, "fuzz.npz");
  (void)t2mx::exporter::t2mx_motion_from_npz(*archive, "fuzz.npz");
  return 0;
}
