// The import pipeline (see dataset_import.h).
#include "training/data/import/dataset_import.h"

#include <sys/stat.h>

#include "training/data/packed/packed_writer.h"
#include "training/data/preprocess/frame_rate.h"
#include "training/data/preprocess/mirror_sample.h"

namespace t2mx::data {

Status prepare_sample(MotionSample* sample, const motion::Skeleton& canonical, bool smooth,
                      float cutoff_hz, ImportReport* report) {
  Status resampled = resample_sample_to_30fps(sample);
  if (!resampled.is_ok()) return resampled.with_context("sample '%s'", sample->id.c_str());
  if (sample->form != MotionForm::kSmplx || !sample->modalities.body) return Status::success();
  Result<double> before = measure_jitter(sample->smplx, canonical);
  if (!before.ok()) {
    // Too short to measure: still smoothed if asked (the filter needs only 2 frames).
    if (smooth) T2MX_RETURN_IF_ERROR(lowpass_sequence(sample->smplx, cutoff_hz, &sample->smplx));
    return Status::success();
  }
  double after = before.value();
  if (smooth) {
    T2MX_RETURN_IF_ERROR(lowpass_sequence(sample->smplx, cutoff_hz, &sample->smplx));
    T2MX_ASSIGN_OR_RETURN(after, measure_jitter(sample->smplx, canonical));
    ++report->smoothed;
  }
  const double n = static_cast<double>(report->jitter_measured);
  report->mean_jitter_before = (report->mean_jitter_before * n + before.value()) / (n + 1.0);
  report->mean_jitter_after = (report->mean_jitter_after * n + after) / (n + 1.0);
  ++report->jitter_measured;
  return Status::success();
}

namespace {

// True when `a` and `b` name one existing file (hard links and "./x" included).
bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

}  // namespace

Status import_dataset(const std::string& src, const std::string& out, const ImportOptions& options,
                      ImportReport* report, const ImportProgress& progress) {
  if (options.canonical == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "import: options.canonical is null");
  }
  *report = ImportReport{};
  T2MX_ASSIGN_OR_RETURN(SourceScan scan, scan_source(src, options.format));
  report->files_total = scan.items.size();
  if (scan.items.empty()) {
    return Status::error(StatusCode::kNotFound, "%s: no .npy, .npz or .bvh files", src.c_str());
  }
  // `data import X -o X` would replace its own input with the packed result.
  if (same_file(src, out)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s: the output is the input; choose another -o", out.c_str());
  }
  for (const SourceItem& item : scan.items) {
    if (same_file(item.path, out)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "%s: the output is one of the inputs; choose another -o", out.c_str());
    }
  }
  ReaderContext context;
  context.canonical = options.canonical;
  context.source = options.source.empty() ? scan.default_source : options.source;
  context.notes = &report->notes;
  context.keep_all_humanml3d_clips = options.keep_all_humanml3d_clips;

  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<PackedDatasetWriter> writer,
                        PackedDatasetWriter::create(out, options.canonical));
  for (std::size_t i = 0; i < scan.items.size(); ++i) {
    const SourceItem& item = scan.items[i];
    const bool motionx = item.format == SourceFormat::kMotionX ||
                         (item.format == SourceFormat::kAuto && item.path.size() > 4 &&
                          item.path.compare(item.path.size() - 4, 4, ".npy") == 0);
    context.quality = options.quality.value_or(motionx ? Quality::kLower : Quality::kHigh);
    std::vector<MotionSample> samples;
    Status read = read_source_item(scan, item, context, &samples);
    // Prepare and add all of a file's samples, or none of them.
    std::vector<MotionSample> ready;
    for (std::size_t k = 0; read.is_ok() && k < samples.size(); ++k) {
      MotionSample& s = samples[k];
      const bool smooth =
          options.smoothing == SmoothingMode::kOn ||
          (options.smoothing == SmoothingMode::kAuto && s.quality == Quality::kLower);
      read = prepare_sample(&s, *options.canonical, smooth, options.smoothing_cutoff_hz, report);
      if (!read.is_ok()) break;
      read = validate_sample(s).with_context("sample '%s'", s.id.c_str());
      if (!read.is_ok()) break;
      if (options.mirror && s.form == MotionForm::kSmplx &&
          (s.modalities.body || s.modalities.hand)) {
        MotionSample mirrored;
        read = mirror_sample(s, &mirrored);
        if (!read.is_ok()) break;
        ready.push_back(std::move(mirrored));
      }
      ready.push_back(std::move(s));
    }
    if (read.is_ok()) {
      for (const MotionSample& s : ready) {
        read = writer->add(s);
        if (!read.is_ok()) break;
        ++report->samples_written;
        if (s.mirrored && s.form == MotionForm::kSmplx) ++report->mirrors_written;
      }
    }
    if (read.is_ok()) {
      ++report->files_read;
    } else {
      std::string reason = read.message();
      if (reason.find(item.path) == std::string::npos) reason = item.path + ": " + reason;
      report->skipped.push_back(reason);
    }
    if (progress) progress(i + 1, scan.items.size());
  }
  if (writer->num_samples() == 0) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: no sample could be imported (%zu files "
                         "skipped)",
                         src.c_str(), report->skipped.size());
  }
  return writer->finish(options.seed);
}

}  // namespace t2mx::data
