// Text files that travel with motion files: reading their lines, parsing HumanML3D's caption
// lines, and finding the text file of a motion file in the layouts the datasets ship.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "runtime/core/result.h"

namespace t2mx::data {

// Caption files longer than this are refused (HumanML3D's longest is a few kB).
constexpr std::size_t kMaxTextFileBytes = 16u << 20;

// The non-empty lines of a UTF-8 text file, trimmed of surrounding whitespace and a trailing
// '\r'. Errors: kNotFound / kIoError naming the path; kInvalidFile for a line holding a NUL
// byte (naming the line) or anything but a regular file (a FIFO is refused without blocking);
// kOutOfRange past kMaxTextFileBytes.
Result<std::vector<std::string>> read_text_lines(const std::string& path);

// One line of a HumanML3D texts/*.txt: "caption#tagged tokens#start#end" (start/end in seconds
// of the 20 fps clip; 0 and 0, or NaN, mean the whole clip).
struct CaptionLine {
  std::string caption;
  double start_seconds = 0.0;
  double end_seconds = 0.0;
  bool whole_clip() const { return !(start_seconds > 0.0) && !(end_seconds > 0.0); }
};

// Parses one caption line. A line with only a caption (no '#') is a whole-clip caption.
// Errors (kInvalidFile): empty caption, start/end that are not numbers.
Result<CaptionLine> parse_caption_line(const std::string& line);

// The caption part of a text line in any of our formats (text before the first '#').
std::string caption_of(const std::string& line);

// The text file of `motion_path` found under `root`: "<stem>.txt" beside it, else a parallel
// tree the datasets use: for every ancestor folder A of the file (up to root's parent) and every
// text folder T in {"texts", "texts/semantic_labels"}, A/T/<the file's path below A with its first
// k components dropped>.txt (Motion-X: motion_data/smplx_322/idea400/x.npy ->
// texts/semantic_labels/idea400/x.txt). Returns "" when none exists.
std::string find_text_file(const std::string& root, const std::string& motion_path);

// Number of words in `text` (maximal runs of non-space bytes), for the Table 2 report.
int count_words(const std::string& text);

}  // namespace t2mx::data
