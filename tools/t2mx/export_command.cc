// `t2mx export`: argument parsing, reading the motion (any SMPL-X layout), loading the rig,
// and writing the chosen format through runtime/export.
#include "tools/t2mx/export_command.h"

#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include "runtime/export/motion_export.h"
#include "runtime/export/smplx_motion_files.h"
#include "runtime/rig/rig.h"

namespace t2mx::tools {
namespace {

constexpr const char* kUsage =
    "usage: t2mx export MOTION -o OUT.glb|OUT.bvh|OUT.npz|OUT.npy [--rig RIG.t2mxrig]\n"
    "                   [--npz-layout amass|t2mx] [--gender NAME] [--bvh-units m|cm]\n";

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
    "--rig    the rig to pose (default: $T2MX_RIG, else the stand-in rig %s)\n"
    "--gender 'gender' written into AMASS files (default neutral)\n"
    "Exit status: 0 done, 1 bad input or output file, 2 bad usage.\n";

bool file_exists(const char* path) {
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) return false;
  std::fclose(f);
  return true;
}

int usage_error(std::FILE* err, const char* message, const char* argument) {
  std::fprintf(err, "t2mx export: %s%s%s\n%s", message, argument != nullptr ? " " : "",
               argument != nullptr ? argument : "", kUsage);
  return 2;
}

}  // namespace

const char* default_rig_path() {
  const char* env = std::getenv("T2MX_RIG");
  if (env != nullptr && env[0] != '\0') return env;
  return T2MX_STANDIN_RIG_PATH;
}

int export_command(int argc, char** argv, std::FILE* out, std::FILE* err) {
  const char* motion_path = nullptr;
  const char* output_path = nullptr;
  const char* rig_path = nullptr;
  exporter::MotionExportOptions options;
  bool t2mx_npz = false;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      std::fprintf(out, "%s", kUsage);
      std::fprintf(out, kHelp, default_rig_path());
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
  const char* rig_file = rig_path != nullptr ? rig_path : default_rig_path();
  if (rig_path != nullptr || needs_rig || file_exists(rig_file)) {
    Result<rig::Rig> loaded = rig::Rig::open(rig_file);
    if (!loaded.ok()) {
      std::fprintf(err, "t2mx export: rig: %s\n", loaded.status().message());
      if (rig_path == nullptr)
        std::fprintf(err, "t2mx export: pass a rig with --rig RIG.t2mxrig\n");
      return 1;
    }
    rig.emplace(std::move(loaded).value());
  }

  const float origin[3] = {0.0f, 0.0f, 0.0f};
  exporter::SmplxFileLayout layout;
  Result<motion::SmplxSequence> first =
      exporter::read_smplx_motion_file(motion_path, origin, &layout);
  if (!first.ok()) {
    std::fprintf(err, "t2mx export: %s\n", first.status().message());
    return 1;
  }
  motion::SmplxSequence sequence = std::move(first).value();
  if (layout == exporter::SmplxFileLayout::kAmass && rig.has_value()) {
    // Turning Z up into Y up rotates about the rest pelvis, which depends on the betas just read.
    float pelvis[3];
    exporter::pelvis_rest_from_rig(*rig, sequence.betas, pelvis);
    Result<motion::SmplxSequence> again =
        exporter::read_smplx_motion_file(motion_path, pelvis, &layout);
    if (!again.ok()) {
      std::fprintf(err, "t2mx export: %s\n", again.status().message());
      return 1;
    }
    sequence = std::move(again).value();
  }
  if (sequence.frames.empty()) {
    std::fprintf(err, "t2mx export: %s: the motion has no frames\n", motion_path);
    return 1;
  }
  Status written = exporter::export_motion(sequence, rig.has_value() ? &*rig : nullptr, chosen,
                                           output_path, options);
  if (!written.is_ok()) {
    std::fprintf(err, "t2mx export: %s\n", written.message());
    return 1;
  }
  static const char* const kLayoutNames[] = {"t2mx", "AMASS", "Motion-X", "BVH"};
  std::fprintf(out, "%s: %zu frames at %g fps (%s) -> %s\n", motion_path, sequence.frames.size(),
               static_cast<double>(sequence.fps), kLayoutNames[static_cast<int>(layout)],
               output_path);
  return 0;
}

int run_export(int argc, char** argv) {
  return export_command(argc, argv, stdout, stderr);
}

}  // namespace t2mx::tools
