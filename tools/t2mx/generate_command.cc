// `t2mx generate`: argument parsing, the model and rig, the streaming session run sentence by
// sentence, and the outputs (motion file, preview, summary).
#include "tools/t2mx/generate_command.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "platform/atomic_file.h"
#include "platform/regular_file.h"
#include "runtime/export/json_text.h"
#include "runtime/export/motion_export.h"
#include "runtime/model/model.h"
#include "runtime/rig/rig.h"
#include "runtime/session/motion_session.h"
#include "tools/t2mx/export_command.h"
#if T2MX_HAVE_PREVIEW
#include "tools/plot/motion_preview.h"
#endif

namespace t2mx::tools {
namespace {

constexpr const char* kUsage =
    "usage: t2mx generate \"TEXT\" -o OUT.glb|OUT.bvh|OUT.npz|OUT.npy [--then \"NEXT TEXT\"]...\n"
    "                     [--model M] [--seed S] [--temperature T] [--top-k K] [--top-p P]\n"
    "                     [--seconds S] [--rig R] [--preview OUT.png] [--json]\n"
    "                     [--decoder-backend t2mx|xnnpack]\n";
constexpr const char* kHelp =
    "Generates a motion of the body, hands and face from a sentence, on the device runtime.\n"
    "\n"
    "TEXT            what the avatar does, e.g. \"a person waves the right hand and smiles\"\n"
    "-o OUT          .glb (skinned avatar, animation, expression morph weights), .bvh (55 "
    "joints),\n"
    "                .npz (AMASS layout), .npy (Motion-X 322); replaced in one step\n"
    "--then TEXT     the next sentence, continuing the motion (repeatable)\n"
    "--model M       a .t2mx model (default: the bundled one, first of %s)\n"
    "--seed S        sampling seed, 0..2^64-1 (default 0): the same seed gives the same file\n"
    "--temperature T logits divided by T, > 0; 0 = greedy (default 1)\n"
    "--top-k K       sample among the K most likely tokens (default 0: all)\n"
    "--top-p P       sample among the most likely tokens reaching mass P, in (0, 1] (default 1)\n"
    "--seconds S     each sentence's length: exactly round(S x 30) frames per sentence\n"
    "                (default: the model decides when the motion ends)\n"
    "--rig R         the rig to pose (default: $T2MX_RIG, else the stand-in rig)\n"
    "--preview PNG   a picture: key frames from the front, both hands, the expression curves\n"
    "--json          print a JSON summary on stdout (decoder backend, tokens per part,\n"
    "                frames, timings)\n"
    "--decoder-backend B\n"
    "                who runs the VQ decoders' convolutions: t2mx (default; int8 kernels,\n"
    "                weights in place) or xnnpack (XNNPACK's f32 convolution on the\n"
    "                dequantized weights; more memory and slower, see the README)\n"
    "Exit status: 0 done, 1 a model, rig or output that cannot be read or written (nothing is\n"
    "left half-written), 2 bad usage.\n";

int usage_error(std::FILE* err, const std::string& message) {
  std::fprintf(err, "t2mx generate: %s\n%s", message.c_str(), kUsage);
  return 2;
}

bool parse_u64(const char* text, std::uint64_t* out) {
  if (text == nullptr || *text == '\0' || *text == '-' || *text == '+') return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (errno == ERANGE || *end != '\0') return false;
  *out = v;
  return true;
}

bool parse_float(const char* text, float low, float high, bool low_open, float* out) {
  if (text == nullptr) return false;
  char* end = nullptr;
  const float v = std::strtof(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v > high || v < low ||
      (low_open && v == low))
    return false;
  *out = v;
  return true;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct SentenceFigures {
  std::string text;
  int tokens[3] = {0, 0, 0};  // body, hand, face
  int frames = 0;
  double begin_seconds = 0.0;
};

std::string summary_json(const std::string& output, const std::string& preview,
                         const std::string& model_path, vq::DecoderBackend decoder_backend,
                         std::uint64_t seed, int frames, int fps,
                         const std::vector<SentenceFigures>& sentences, double load_ms,
                         double first_frame_ms, int first_frame_tokens, double generate_ms,
                         double write_ms) {
  using exporter::json_string;
  std::string s = "[";
  for (const SentenceFigures& f : sentences) {
    if (s.size() > 1) s += ",";
    s += "{\"text\":" + json_string(f.text) +
         ",\"tokens\":{\"body\":" + std::to_string(f.tokens[0]) +
         ",\"hand\":" + std::to_string(f.tokens[1]) + ",\"face\":" + std::to_string(f.tokens[2]) +
         "},\"frames\":" + std::to_string(f.frames) + "}";
  }
  s += "]";
  char timings[256];
  std::snprintf(timings, sizeof timings,
                "{\"load_ms\":%.3f,\"first_frame_ms\":%.3f,\"first_frame_tokens\":%d,"
                "\"generate_ms\":%.3f,\"write_ms\":%.3f}",
                load_ms, first_frame_ms, first_frame_tokens, generate_ms, write_ms);
  return "{\"output\":" + json_string(output) +
         ",\"preview\":" + (preview.empty() ? std::string("null") : json_string(preview)) +
         ",\"model\":" + json_string(model_path) +
         ",\"decoder_backend\":" + json_string(vq::decoder_backend_name(decoder_backend)) +
         ",\"seed\":" + std::to_string(seed) + ",\"fps\":" + std::to_string(fps) +
         ",\"frames\":" + std::to_string(frames) + ",\"sentences\":" + s +
         ",\"timings\":" + timings + "}\n";
}

}  // namespace

std::vector<std::string> bundled_model_candidates() {
  return asset_candidates("models/t2mx-small.t2mx", T2MX_BUNDLED_MODEL_PATH);
}

int generate_command(int argc, char** argv, std::FILE* out, std::FILE* err) {
  std::vector<std::string> texts;
  const char* output_path = nullptr;
  const char* model_arg = nullptr;
  const char* rig_path = nullptr;
  const char* preview_path = nullptr;
  bool json = false;
  session::SessionOptions options;
  session::MotionModelOptions model_options;
  float seconds = 0.0f;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      std::fprintf(out, "%s", kUsage);
      std::fprintf(out, kHelp, comma_joined(bundled_model_candidates()).c_str());
      return 0;
    } else if (std::strcmp(a, "-o") == 0 || std::strcmp(a, "--output") == 0) {
      if ((output_path = value()) == nullptr) return usage_error(err, "-o needs a file");
    } else if (std::strcmp(a, "--then") == 0) {
      const char* t = value();
      if (t == nullptr) return usage_error(err, "--then needs a sentence");
      texts.emplace_back(t);
    } else if (std::strcmp(a, "--model") == 0) {
      if ((model_arg = value()) == nullptr) return usage_error(err, "--model needs a file");
    } else if (std::strcmp(a, "--rig") == 0) {
      if ((rig_path = value()) == nullptr) return usage_error(err, "--rig needs a file");
    } else if (std::strcmp(a, "--preview") == 0) {
      if ((preview_path = value()) == nullptr) return usage_error(err, "--preview needs a file");
    } else if (std::strcmp(a, "--json") == 0) {
      json = true;
    } else if (std::strcmp(a, "--decoder-backend") == 0) {
      const char* v = value();
      if (v != nullptr && std::strcmp(v, "t2mx") == 0) {
        model_options.decoder_backend = vq::DecoderBackend::kT2mx;
      } else if (v != nullptr && std::strcmp(v, "xnnpack") == 0) {
        model_options.decoder_backend = vq::DecoderBackend::kXnnpack;
      } else {
        return usage_error(err, std::string("--decoder-backend is t2mx or xnnpack, not ") +
                                    (v != nullptr ? v : "nothing"));
      }
    } else if (std::strcmp(a, "--seed") == 0) {
      const char* v = value();
      if (!parse_u64(v, &options.seed))
        return usage_error(err, std::string("--seed takes an integer in 0..2^64-1, not ") +
                                    (v != nullptr ? v : "nothing"));
    } else if (std::strcmp(a, "--temperature") == 0) {
      const char* v = value();
      if (!parse_float(v, 0.0f, 100.0f, false, &options.sampling.temperature))
        return usage_error(err, std::string("--temperature takes a number in [0, 100], not ") +
                                    (v != nullptr ? v : "nothing"));
      options.sampling.greedy = options.sampling.temperature == 0.0f;
    } else if (std::strcmp(a, "--top-k") == 0) {
      const char* v = value();
      float k = 0.0f;
      if (!parse_float(v, 0.0f, 100000.0f, false, &k) || k != std::floor(k))
        return usage_error(err, std::string("--top-k takes a whole number >= 0, not ") +
                                    (v != nullptr ? v : "nothing"));
      options.sampling.top_k = static_cast<int>(k);
    } else if (std::strcmp(a, "--top-p") == 0) {
      const char* v = value();
      if (!parse_float(v, 0.0f, 1.0f, true, &options.sampling.top_p))
        return usage_error(err, std::string("--top-p takes a number in (0, 1], not ") +
                                    (v != nullptr ? v : "nothing"));
    } else if (std::strcmp(a, "--seconds") == 0) {
      const char* v = value();
      if (!parse_float(v, 0.0f, 3600.0f, true, &seconds))
        return usage_error(err, std::string("--seconds takes a number of seconds > 0, not ") +
                                    (v != nullptr ? v : "nothing"));
    } else if (a[0] == '-' && a[1] != '\0') {
      return usage_error(err, std::string("unknown option ") + a);
    } else if (texts.empty()) {
      texts.insert(texts.begin(), a);
    } else {
      return usage_error(err, std::string("unexpected argument '") + a +
                                  "' (one TEXT; more sentences with --then)");
    }
  }
  if (texts.empty()) return usage_error(err, "no TEXT given");
  if (output_path == nullptr) return usage_error(err, "no output given (-o OUT)");
  Result<exporter::ExportFormat> format = exporter::export_format_for_path(output_path);
  if (!format.ok()) return usage_error(err, format.status().message());
  if (preview_path != nullptr) {
    const std::string p = preview_path;
    if (p.size() < 5 || p.compare(p.size() - 4, 4, ".png") != 0)
      return usage_error(err, "--preview writes a .png, not " + p);
    if (p == output_path) return usage_error(err, "--preview and -o name the same file");
#if !T2MX_HAVE_PREVIEW
    return usage_error(err, "--preview: this t2mx was built without Cairo (a runtime-only build)");
#endif
  }
  const bool needs_rig = *format == exporter::ExportFormat::kGlb ||
                         *format == exporter::ExportFormat::kBvh || preview_path != nullptr;
  const bool terminal = ::isatty(::fileno(err)) != 0;

  // The model: --model, else the bundled one.
  const auto t_load = std::chrono::steady_clock::now();
  std::string model_path = model_arg != nullptr ? model_arg : "";
  if (model_path.empty()) {
    for (const std::string& c : bundled_model_candidates()) {
      if (platform::is_regular_file(c.c_str())) {
        model_path = c;
        break;
      }
    }
    if (model_path.empty()) {
      std::fprintf(err, "t2mx generate: no --model given and no bundled model at %s\n",
                   bundled_model_candidates().back().c_str());
      return 1;
    }
  }
  Result<model::Model> model = model::Model::load(model_path.c_str());
  if (!model.ok()) {
    std::fprintf(err, "t2mx generate: model %s: %s\n", model_path.c_str(),
                 model.status().message());
    return 1;
  }
  Result<std::unique_ptr<session::MotionModel>> motion_model =
      session::MotionModel::prepare(*model, nullptr, model_options);
  if (!motion_model.ok()) {
    std::fprintf(err, "t2mx generate: model %s: %s\n", model_path.c_str(),
                 motion_model.status().message());
    return 1;
  }
  const session::MotionModel& mm = **motion_model;
  std::optional<rig::Rig> rig;
  if (!load_command_rig("t2mx generate", rig_path, needs_rig || !mm.has_skeleton(), err, &rig))
    return 1;
  const motion::Skeleton skeleton = mm.has_skeleton() ? mm.skeleton() : rig->rest_skeleton();
  const double load_ms = ms_since(t_load);

  // Each sentence's length: END held back until its tokens are made, then the frames trimmed.
  const int fps = mm.fps();
  int frames_per_sentence = 0;
  if (seconds > 0.0f) {
    frames_per_sentence = static_cast<int>(std::lround(double(seconds) * fps));
    const double token_seconds = double(mm.frames_per_token()) / mm.decoder_fps();
    const int tokens = static_cast<int>(std::ceil(double(seconds) / token_seconds - 1e-9));
    if (frames_per_sentence < 1 || tokens > mm.max_tokens()) {
      char message[160];
      std::snprintf(message, sizeof message,
                    "--seconds %g: this model makes between %.2f and %.1f seconds per sentence",
                    double(seconds), 1.0 / fps, mm.max_tokens() * token_seconds);
      return usage_error(err, message);
    }
    options.sampling.min_tokens = tokens;
    options.sampling.max_tokens = tokens;
  }
  const Status valid = session::validate_session_options(options);
  if (!valid.is_ok()) return usage_error(err, valid.message());

  Result<session::MotionSession> session =
      session::MotionSession::create(mm, nullptr, mm.has_skeleton() ? nullptr : &skeleton);
  if (!session.ok()) {
    std::fprintf(err, "t2mx generate: %s\n", session.status().message());
    return 1;
  }
  motion::SmplxSequence sequence;
  sequence.fps = static_cast<float>(fps);
  std::vector<SentenceFigures> figures;
  std::vector<motion::SmplxFrame> taken(static_cast<std::size_t>(session->queue_capacity()));
  const auto t_generate = std::chrono::steady_clock::now();
  double first_frame_ms = -1.0;
  int first_frame_tokens = -1;  // body tokens made when the first frame was released
  for (std::size_t s = 0; s < texts.size(); ++s) {
    SentenceFigures f;
    f.text = texts[s];
    f.begin_seconds = double(sequence.frames.size()) / fps;
    const Status started =
        s == 0 ? session->begin(texts[s], options) : session->continue_with(texts[s], options);
    if (!started.is_ok()) {
      std::fprintf(err, "t2mx generate: sentence %zu '%s': %s\n", s + 1, texts[s].c_str(),
                   started.message());
      return started.code() == StatusCode::kInvalidArgument ? 2 : 1;
    }
    const std::size_t first = sequence.frames.size();
    bool ended = false;
    while (!ended) {
      if (session->queue_free() < session->step_release_bound()) {
        const int n = session->take_frames(taken.data(), static_cast<int>(taken.size()));
        sequence.frames.insert(sequence.frames.end(), taken.begin(), taken.begin() + n);
      }
      session::StepResult step;
      const Status stepped = session->step(&step);
      if (!stepped.is_ok()) {
        std::fprintf(err, "t2mx generate: sentence %zu: %s\n", s + 1, stepped.message());
        return 1;
      }
      ended = step.motion_ended;
      if (!step.tokens.body_ended) {
        f.tokens[0] += step.tokens.body >= 0;
        f.tokens[1] += step.tokens.hand >= 0;
        f.tokens[2] += step.tokens.face >= 0;
      }
      if (first_frame_ms < 0.0 && step.frames_released > 0) {
        first_frame_ms = ms_since(t_generate);
        first_frame_tokens = f.tokens[0];
      }
      if (terminal) {
        std::fprintf(err, "\rt2mx generate: sentence %zu/%zu: %d tokens", s + 1, texts.size(),
                     f.tokens[0]);
      }
    }
    int n = 0;
    while ((n = session->take_frames(taken.data(), static_cast<int>(taken.size()))) > 0) {
      sequence.frames.insert(sequence.frames.end(), taken.begin(), taken.begin() + n);
    }
    if (frames_per_sentence > 0 && sequence.frames.size() > first + frames_per_sentence) {
      sequence.frames.resize(first + static_cast<std::size_t>(frames_per_sentence));
    }
    f.frames = static_cast<int>(sequence.frames.size() - first);
    figures.push_back(f);
  }
  if (terminal) std::fprintf(err, "\n");
  const double generate_ms = ms_since(t_generate);
  if (sequence.frames.empty()) {
    std::fprintf(err, "t2mx generate: the model ended the motion before its first frame\n");
    return 1;
  }

  // The preview is drawn before anything is written, so a preview that fails leaves no motion
  // file behind; both files are then written atomically (temporary name, rename).
  const auto t_write = std::chrono::steady_clock::now();
  std::string png;
#if T2MX_HAVE_PREVIEW
  if (preview_path != nullptr) {
    // One sentence: it is the title. Several: numbered in the title, their spans labelled by
    // number (a whole sentence in every frame title would not fit).
    plot::MotionPreviewOptions preview;
    preview.side_view = true;
    preview.title = texts.front();
    if (texts.size() > 1) {
      preview.title.clear();
      for (std::size_t s = 0; s < texts.size(); ++s) {
        preview.title += (s > 0 ? "   " : "") + std::to_string(s + 1) + ": " + texts[s];
      }
    }
    preview.key_frames = std::max(2, static_cast<int>(sequence.frames.size() / (fps / 2)) + 1);
    preview.key_frames = std::min(preview.key_frames, 12);
    for (std::size_t s = 0; s < figures.size() && figures.size() > 1; ++s) {
      const SentenceFigures& f = figures[s];
      preview.spans.push_back({plot::PreviewTrack::kBody, f.begin_seconds,
                               f.begin_seconds + double(f.frames) / fps,
                               "sentence " + std::to_string(s + 1)});
    }
    Result<plot::Figure> figure = plot::motion_preview(sequence, skeleton, preview);
    Result<std::string> drawn =
        figure.ok() ? figure->to_png() : Result<std::string>(figure.status());
    if (!drawn.ok()) {
      std::fprintf(err, "t2mx generate: preview: %s\n", drawn.status().message());
      return 1;
    }
    png = std::move(drawn).value();
  }
#endif
  // The preview's temporary is opened and filled first (a folder that is missing fails here,
  // before the motion is touched), and renamed over its target only once the motion is written.
  std::optional<platform::AtomicFile> png_file;
  if (preview_path != nullptr) {
    Result<platform::AtomicFile> opened = platform::AtomicFile::create(preview_path);
    const Status filled = opened.ok() ? opened->write(png.data(), png.size()) : opened.status();
    if (!filled.is_ok()) {
      std::fprintf(err, "t2mx generate: preview: %s\n", filled.message());
      return 1;
    }
    png_file.emplace(std::move(opened).value());
  }
  const Status written =
      exporter::export_motion(sequence, rig.has_value() ? &*rig : nullptr, *format, output_path);
  if (!written.is_ok()) {
    std::fprintf(err, "t2mx generate: %s\n", written.message());
    return 1;
  }
  if (png_file.has_value()) {
    const Status saved = png_file->commit();
    if (!saved.is_ok()) {
      std::fprintf(err, "t2mx generate: preview: %s\n", saved.message());
      return 1;
    }
  }
  const double write_ms = ms_since(t_write);
  const int frames = static_cast<int>(sequence.frames.size());
  if (json) {
    std::fputs(summary_json(output_path, preview_path != nullptr ? preview_path : "", model_path,
                            model_options.decoder_backend, options.seed, frames, fps, figures,
                            load_ms, first_frame_ms, first_frame_tokens, generate_ms, write_ms)
                   .c_str(),
               out);
  } else {
    std::fprintf(out, "%s: %d frames (%.2f s at %d fps) from %zu sentence(s)\n", output_path,
                 frames, double(frames) / fps, fps, texts.size());
    if (preview_path != nullptr) std::fprintf(out, "%s: preview\n", preview_path);
  }
  return 0;
}

int run_generate(int argc, char** argv) {
  return generate_command(argc, argv, stdout, stderr);
}

}  // namespace t2mx::tools
