// `t2mx export`: argument parsing, reading the motion (any SMPL-X layout), loading the rig,
// and writing the chosen format through runtime/export.
#include "tools/t2mx/export_command.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "platform/regular_file.h"
#include "runtime/export/motion_export.h"
#include "runtime/export/smplx_motion_files.h"
#include "runtime/motion/motion_limits.h"
#include "runtime/motion/resample.h"
#include "runtime/rig/rig.h"

namespace t2mx::tools {
namespace {

constexpr const char* kUsage =
    "usage: t2mx export MOTION -o OUT.glb|OUT.bvh|OUT.npz|OUT.npy [--rig RIG.t2mxrig]\n"
    "                   [--npz-layout amass|t2mx] [--gender NAME] [--bvh-units m|cm] [--fps F]\n";

constexpr const char* kHelp =
    "Converts a SMPL-X motion file into an export format on a rig, e.g. to preview motion data.\n"
    "\n"
    "MOTION   t2mx motion .npz, AMASS .npz (poses (F,165), trans, betas, mocap_frame_rate or\n"
    "         mocap_framerate; Z up, turned Y up on reading), Motion-X .npy (F,322), 30 fps,\n"
    "         or a .bvh in metres naming the 55 SMPL-X joints (as this command writes)\n"
    "-o OUT   .glb: glTF 2.0 binary (skinned mesh, skeleton, animation, expression morph weights)\n"
    "         .bvh: 55-joint BVH (Z/X/Y rotation channels, degrees; metres unless --bvh-units cm)\n"
    "         .npz: AMASS layout (Z up), or t2mx's own with --npz-layout t2mx\n"
    "         .npy: Motion-X 322-dim layout\n"
    "--rig    the rig to pose (default: $T2MX_RIG, which must then load, else the stand-in\n"
    "         rig found first of %s)\n"
    "--gender 'gender' written into AMASS files (default neutral)\n"
    "--fps F  frame rate written (1..1000), resampling (joint rotations slerped, translation\n"
    "         and expression linear); default 30 for .bvh and .glb, the source's rate for\n"
    "         .npz and .npy; 0 keeps the source's rate\n"
    "OUT is replaced in one step (a temporary beside it, renamed): a failed export leaves an\n"
    "existing OUT as it was.\n"
    "Exit status: 0 done, 1 bad input or output file, 2 bad usage.\n";

// stat, never open: a FIFO named here must not block the tool.
bool file_exists(const char* path) {
  return platform::is_regular_file(path);
}

// The rate BVH and glb animations are written at by default (the features' and issue 3's).
constexpr float kDefaultAnimationFps = 30.0f;

int usage_error(std::FILE* err, const char* message, const char* argument) {
  std::fprintf(err, "t2mx export: %s%s%s\n%s", message, argument != nullptr ? " " : "",
               argument != nullptr ? argument : "", kUsage);
  return 2;
}

}  // namespace

std::string comma_joined(const std::vector<std::string>& paths) {
  std::string joined;
  for (const std::string& p : paths) joined += (joined.empty() ? "" : ", ") + p;
  return joined;
}

std::vector<std::string> asset_candidates(const std::string& share_relative,
                                          const char* source_path) {
  std::vector<std::string> candidates;
  // An installed tool: <prefix>/bin/t2mx next to <prefix>/share/t2mx/<share_relative>.
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n > 0) {
    std::string dir(exe, static_cast<std::size_t>(n));
    const std::size_t slash = dir.rfind('/');
    if (slash != std::string::npos) {
      dir.resize(slash);
      candidates.push_back(dir + "/../share/t2mx/" + share_relative);
    }
  }
  // Last resort: the source tree the tool was built from.
  candidates.push_back(source_path);
  return candidates;
}

std::vector<std::string> standin_rig_candidates() {
  return asset_candidates("standin.t2mxrig", T2MX_STANDIN_RIG_PATH);
}

bool load_command_rig(const char* command, const char* rig_path, bool required, std::FILE* err,
                      std::optional<rig::Rig>* rig) {
  // A rig the user named (--rig or $T2MX_RIG) must load: falling back to the stand-in for a
  // mistyped $T2MX_RIG moved an AMASS file's translation by 0.9 m without a word.
  const char* env_rig = std::getenv("T2MX_RIG");
  if (rig_path == nullptr && env_rig != nullptr && env_rig[0] != '\0') rig_path = env_rig;
  const char* rig_source = rig_path == nullptr   ? nullptr
                           : rig_path == env_rig ? "$T2MX_RIG"
                                                 : "--rig";
  const std::string rig_file = rig_path != nullptr ? std::string(rig_path) : default_rig_path();
  if (rig_file.empty() && required) {
    const std::string tried = comma_joined(standin_rig_candidates());
    std::fprintf(err,
                 "%s: rig: no --rig given, $T2MX_RIG unset and no stand-in rig at %s\n"
                 "%s: pass a rig with --rig RIG.t2mxrig\n",
                 command, tried.c_str(), command);
    return false;
  }
  if (rig_path == nullptr && !required && !file_exists(rig_file.c_str())) return true;
  Result<rig::Rig> loaded = rig::Rig::open(rig_file.c_str());
  if (!loaded.ok()) {
    std::fprintf(err, "%s: rig%s%s: %s\n", command, rig_source != nullptr ? " from " : "",
                 rig_source != nullptr ? rig_source : "", loaded.status().message());
    if (rig_path == nullptr) std::fprintf(err, "%s: pass a rig with --rig RIG.t2mxrig\n", command);
    return false;
  }
  rig->emplace(std::move(loaded).value());
  return true;
}

std::string default_rig_path() {
  const char* env = std::getenv("T2MX_RIG");
  if (env != nullptr && env[0] != '\0') return env;
  for (const std::string& candidate : standin_rig_candidates()) {
    if (file_exists(candidate.c_str())) return candidate;
  }
  return "";
}

int export_command(int argc, char** argv, std::FILE* out, std::FILE* err) {
  const char* motion_path = nullptr;
  const char* output_path = nullptr;
  const char* rig_path = nullptr;
  exporter::MotionExportOptions options;
  bool t2mx_npz = false;
  float fps = -1.0f;  // < 0: the format's default
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      std::fprintf(out, "%s", kUsage);
      std::fprintf(out, kHelp, comma_joined(standin_rig_candidates()).c_str());
      return 0;
    } else if (std::strcmp(a, "-o") == 0 || std::strcmp(a, "--output") == 0) {
      if ((output_path = value()) == nullptr) return usage_error(err, "missing file after", a);
    } else if (std::strcmp(a, "--rig") == 0) {
      if ((rig_path = value()) == nullptr) return usage_error(err, "missing file after", a);
    } else if (std::strcmp(a, "--gender") == 0) {
      const char* g = value();
      if (g == nullptr) return usage_error(err, "missing name after", a);
      options.gender = g;
    } else if (std::strcmp(a, "--npz-layout") == 0) {
      const char* l = value();
      if (l == nullptr || (std::strcmp(l, "amass") != 0 && std::strcmp(l, "t2mx") != 0)) {
        return usage_error(err, "--npz-layout takes amass or t2mx, not",
                           l != nullptr ? l : "nothing");
      }
      t2mx_npz = std::strcmp(l, "t2mx") == 0;
    } else if (std::strcmp(a, "--bvh-units") == 0) {
      const char* u = value();
      if (u == nullptr || (std::strcmp(u, "m") != 0 && std::strcmp(u, "cm") != 0)) {
        return usage_error(err, "--bvh-units takes m or cm, not", u != nullptr ? u : "nothing");
      }
      options.bvh_units_per_metre = std::strcmp(u, "cm") == 0 ? 100.0f : 1.0f;
    } else if (std::strcmp(a, "--fps") == 0) {
      const char* f = value();
      char* end = nullptr;
      fps = f != nullptr ? std::strtof(f, &end) : -1.0f;
      if (f == nullptr || end == f || *end != '\0' ||
          !(fps == 0.0f || (fps >= motion::kMinFps && fps <= motion::kMaxFps))) {
        return usage_error(err, "--fps takes a frame rate in [1, 1000] (0: the source's), not",
                           f != nullptr ? f : "nothing");
      }
    } else if (a[0] == '-' && a[1] != '\0') {
      return usage_error(err, "unknown option", a);
    } else if (motion_path == nullptr) {
      motion_path = a;
    } else {
      return usage_error(err, "unexpected argument", a);
    }
  }
  if (motion_path == nullptr) return usage_error(err, "no MOTION file given", nullptr);
  if (output_path == nullptr) return usage_error(err, "no output given (-o OUT)", nullptr);
  Result<exporter::ExportFormat> format = exporter::export_format_for_path(output_path);
  if (!format.ok()) return usage_error(err, format.status().message(), nullptr);
  exporter::ExportFormat chosen = format.value();
  if (chosen == exporter::ExportFormat::kAmass && t2mx_npz) chosen = exporter::ExportFormat::kT2mx;
  const bool needs_rig =
      chosen == exporter::ExportFormat::kGlb || chosen == exporter::ExportFormat::kBvh;

  // The rig: required for glb/bvh; for npz/npy only the pelvis rest position comes from it.
  std::optional<rig::Rig> rig;
  if (!load_command_rig("t2mx export", rig_path, needs_rig, err, &rig)) return 1;

  // Read once, turning Z up into Y up about the origin; an AMASS file's turn belongs about the
  // rest pelvis, which depends on the betas just read, so move its pivot there afterwards.
  const float origin[3] = {0.0f, 0.0f, 0.0f};
  exporter::SmplxFileLayout layout;
  Result<motion::SmplxSequence> read =
      exporter::read_smplx_motion_file(motion_path, origin, &layout);
  if (!read.ok()) {
    std::fprintf(err, "t2mx export: %s\n", read.status().message());
    return 1;
  }
  motion::SmplxSequence sequence = std::move(read).value();
  if (layout == exporter::SmplxFileLayout::kAmass && rig.has_value()) {
    float pelvis[3];
    exporter::pelvis_rest_from_rig(*rig, sequence.betas, pelvis);
    exporter::move_z_up_to_y_up_pivot(&sequence, origin, pelvis);
  }
  if (sequence.frames.empty()) {
    std::fprintf(err, "t2mx export: %s: the motion has no frames\n", motion_path);
    return 1;
  }
  // BVH and glb are written at 30 fps unless --fps says otherwise (0: the source's rate).
  const float source_fps = sequence.fps;
  const std::size_t source_frames = sequence.frames.size();
  const float target_fps = fps >= 0.0f ? fps : (needs_rig ? kDefaultAnimationFps : 0.0f);
  if (target_fps > 0.0f && target_fps != sequence.fps) {
    motion::SmplxSequence resampled;
    Status status = motion::resample_sequence(sequence.view(), target_fps, &resampled);
    if (!status.is_ok()) {
      std::fprintf(err, "t2mx export: %s: %s\n", motion_path, status.message());
      return 1;
    }
    sequence = std::move(resampled);
  }
  Status written = exporter::export_motion(sequence, rig.has_value() ? &*rig : nullptr, chosen,
                                           output_path, options);
  if (!written.is_ok()) {
    std::fprintf(err, "t2mx export: %s\n", written.message());
    return 1;
  }
  static const char* const kLayoutNames[] = {"t2mx", "AMASS", "Motion-X", "BVH"};
  std::fprintf(out, "%s: %zu frames at %g fps (%s) -> %s", motion_path, source_frames,
               static_cast<double>(source_fps), kLayoutNames[static_cast<int>(layout)],
               output_path);
  if (sequence.frames.size() != source_frames || sequence.fps != source_fps) {
    std::fprintf(out, " (resampled: %zu frames at %g fps)", sequence.frames.size(),
                 static_cast<double>(sequence.fps));
  }
  std::fprintf(out, "\n");
  return 0;
}

int run_export(int argc, char** argv) {
  return export_command(argc, argv, stdout, stderr);
}

}  // namespace t2mx::tools
