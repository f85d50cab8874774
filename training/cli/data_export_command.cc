// `t2mx-train data export PACKED (--index N | --match TEXT) -o OUT`: one sample of a packed
// dataset back to a motion file (.glb, .bvh, .npz, .npy through runtime/export, posed on a rig)
// or a preview image (.png: key frames, hands, face and time curves, tools/plot), with its
// caption and labels on stdout (--json: one JSON object).
#include <cstdio>
#include <string>

#include "runtime/export/motion_export.h"
#include "runtime/rig/rig.h"
#include "tools/plot/motion_preview.h"
#include "training/cli/arguments.h"
#include "training/cli/canonical_skeleton.h"
#include "training/data/packed/packed_sample_motion.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train data export PACKED (--index N | --match TEXT) -o "
    "OUT.glb|.bvh|.npz|.npy|.png\n"
    "                              [--rig RIG.t2mxrig] [--frames K] [--json]\n"
    "\n"
    "Writes one sample of a packed dataset (e.g. the synthetic benchmark of data synth) as the\n"
    "motion its features describe: decoded on the rig's rest skeleton (features start at the\n"
    "origin facing +Z), then exported like `t2mx export` does, or drawn as a preview.\n"
    "\n"
    "  --index N       the sample at index N (0-based, the file's order)\n"
    "  --match TEXT    the first sample whose caption contains TEXT (case-insensitive)\n"
    "  -o, --output    .glb  glTF 2.0 binary (skinned rig mesh, skeleton, animation, face)\n"
    "                  .bvh  55-joint BVH in metres   .npz  AMASS layout (Z up)\n"
    "                  .npy  Motion-X 322-dim layout\n"
    "                  .png  preview: K key frames of the body, both hands and a face schematic,\n"
    "                        joint speeds, finger closure and expression over time, with the\n"
    "                        sample's labels shaded\n"
    "  --rig PATH      rig whose rest skeleton the dataset was packed on, and that .glb/.bvh\n"
    "                  pose (default: the stand-in rig)\n"
    "  --frames K      key frames in a .png (default 6)\n"
    "  --json          print the sample (index, id, source, split, modalities, texts, labels\n"
    "                  with frames and seconds) and the output path as one JSON object\n"
    "  -h, --help      this help\n"
    "\n"
    "Exit status: 0 written, 1 failed (unreadable dataset or rig, no such sample, write error),\n"
    "2 usage error.\n";

int usage_error(const std::string& message) {
  std::fprintf(stderr, "t2mx-train data export: %s\n\n%s", message.c_str(), kUsage);
  return 2;
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

plot::PreviewTrack preview_track(data::LabelTrack track) {
  switch (track) {
    case data::LabelTrack::kHandGesture:
      return plot::PreviewTrack::kHand;
    case data::LabelTrack::kFaceExpression:
      return plot::PreviewTrack::kFace;
    case data::LabelTrack::kBodyAction:
      break;
  }
  return plot::PreviewTrack::kBody;
}

Status write_preview(const data::PackedSampleView& sample, const motion::SmplxSequence& sequence,
                     const motion::Skeleton& skeleton, int key_frames, const std::string& path) {
  plot::MotionPreviewOptions options;
  options.key_frames = key_frames;
  options.body = sample.modalities.body;
  options.hands = sample.modalities.hand;
  options.face = sample.modalities.face;
  const std::string caption = sample.texts.empty() ? "" : std::string(sample.texts.front());
  options.title = std::string(sample.id) + " (" + std::string(sample.source) + "): " + caption;
  for (const data::PackedLabelView& l : sample.labels) {
    options.spans.push_back({preview_track(l.track), l.begin_frame / sequence.fps,
                             l.end_frame / sequence.fps, std::string(l.label)});
  }
  T2MX_ASSIGN_OR_RETURN(const plot::Figure figure,
                        plot::motion_preview(sequence, skeleton, options));
  return figure.write_png(path);
}

}  // namespace

int run_data_export(int argc, char** argv) {
  Arguments args;
  std::string error;
  const std::vector<OptionSpec> specs = {{"--index", nullptr, true},  {"--match", nullptr, true},
                                         {"--output", "-o", true},    {"--rig", nullptr, true},
                                         {"--frames", nullptr, true}, {"--json", nullptr, false},
                                         {"--help", "-h", false}};
  if (!parse_arguments(argc, argv, specs, &args, &error)) return usage_error(error);
  if (args.has("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (args.positional.size() != 1) return usage_error("need one PACKED file");
  if (args.has("--index") == args.has("--match")) {
    return usage_error("give exactly one of --index N and --match TEXT");
  }
  if (!args.has("--output")) return usage_error("no output given (-o OUT)");
  unsigned long long index = 0, frames = 6;
  if (args.has("--index") && !parse_uint64(args.get("--index"), &index)) {
    return usage_error("--index takes a sample index >= 0, not '" + args.get("--index") + "'");
  }
  if (args.has("--frames") &&
      (!parse_uint64(args.get("--frames"), &frames) || frames < 1 || frames > 24)) {
    return usage_error("--frames takes 1..24, not '" + args.get("--frames") + "'");
  }
  const std::string output = args.get("--output");
  const bool png = ends_with(output, ".png");
  exporter::ExportFormat format = exporter::ExportFormat::kGlb;
  if (!png) {
    Result<exporter::ExportFormat> chosen = exporter::export_format_for_path(output);
    if (!chosen.ok()) return usage_error(std::string(chosen.status().message()) + " (or .png)");
    format = chosen.value();
  }

  Result<data::PackedDataset> dataset = data::PackedDataset::open(args.positional[0]);
  if (!dataset.ok()) {
    std::fprintf(stderr, "t2mx-train data export: %s\n", dataset.status().message());
    return 1;
  }
  if (args.has("--match")) {
    Result<std::size_t> found = data::find_sample_by_text(dataset.value(), args.get("--match"));
    if (!found.ok()) {
      std::fprintf(stderr, "t2mx-train data export: --match: %s\n", found.status().message());
      return 1;
    }
    index = found.value();
  }
  if (index >= dataset->num_samples()) {
    std::fprintf(stderr, "t2mx-train data export: --index %llu: %s has %zu samples\n", index,
                 args.positional[0].c_str(), dataset->num_samples());
    return 1;
  }
  const std::string rig_path = args.get("--rig", default_rig_path());
  Result<rig::Rig> rig = rig::Rig::open(rig_path.c_str());
  if (!rig.ok()) {
    std::fprintf(stderr, "t2mx-train data export: --rig %s: %s\n", rig_path.c_str(),
                 rig.status().message());
    return 1;
  }
  Result<motion::Skeleton> skeleton = load_canonical_skeleton(rig_path);
  if (!skeleton.ok()) {
    std::fprintf(stderr, "t2mx-train data export: %s\n", skeleton.status().message());
    return 1;
  }
  Result<motion::SmplxSequence> sequence =
      data::sample_motion(dataset.value(), static_cast<std::size_t>(index), skeleton.value());
  if (!sequence.ok()) {
    std::fprintf(stderr, "t2mx-train data export: %s\n", sequence.status().message());
    return 1;
  }
  const data::PackedSampleView sample = dataset->sample(static_cast<std::size_t>(index));
  const Status written =
      png ? write_preview(sample, sequence.value(), skeleton.value(), static_cast<int>(frames),
                          output)
          : exporter::export_motion(sequence.value(), &rig.value(), format, output);
  if (!written.is_ok()) {
    std::fprintf(stderr, "t2mx-train data export: %s\n", written.message());
    return 1;
  }
  if (args.has("--json")) {
    std::string json = data::sample_json(dataset.value(), static_cast<std::size_t>(index));
    json.pop_back();  // the closing brace: the output goes inside the object
    std::printf("%s, \"output\": %s}\n", json.c_str(), data::json_string(output).c_str());
  } else {
    std::printf("wrote sample %llu (%.*s, %d frames) to %s\n", index,
                static_cast<int>(sample.id.size()), sample.id.data(), sample.num_frames,
                output.c_str());
    for (std::string_view text : sample.texts) {
      std::printf("  text: %.*s\n", static_cast<int>(text.size()), text.data());
    }
    for (const data::PackedLabelView& l : sample.labels) {
      std::printf("  %s %.*s: frames %d-%d (%.2f-%.2f s), intensity %.2f\n",
                  data::label_track_name(l.track), static_cast<int>(l.label.size()), l.label.data(),
                  l.begin_frame, l.end_frame, l.begin_frame / sequence->fps,
                  l.end_frame / sequence->fps, static_cast<double>(l.intensity));
    }
  }
  return 0;
}

}  // namespace t2mx::train_cli
