// A picture of a motion a person can check at a glance, drawn with the plotting library
// (figure.h): key frames of the whole body as stick figures (forward kinematics of the SMPL-X
// joints on a skeleton, seen from the front-left, and from the side on request), close-ups of both
// hands in their wrist's frame (fingers curl as the hand closes), a schematic face per key frame
// driven by the expression coefficients, and time curves below: joint speeds (jitter shows as
// spikes), finger closure per hand, and the expression coefficients, with labelled time spans (e.g.
// a dataset's ground-truth labels) shaded behind them.
//
// The face schematic reads coefficients 0..4 as the stand-in rig's expression components
// (converter/rig/standin_rig.h: smile, frown, jaw_open, brows_up, eyes_closed), which the
// synthetic benchmark drives; other rigs' coefficients have no such meaning, so callers turn
// the face rows off for them. Used by `t2mx-train data export -o OUT.png`; built for
// `t2mx generate --preview` too.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"
#include "tools/plot/figure.h"

namespace t2mx::plot {

enum class PreviewTrack { kBody, kHand, kFace };

// A labelled time span drawn behind the curves of its track.
struct PreviewSpan {
  PreviewTrack track = PreviewTrack::kBody;
  double begin_seconds = 0.0, end_seconds = 0.0;
  std::string text;
};

struct MotionPreviewOptions {
  std::string title;
  int key_frames = 6;      // evenly spaced from the first frame to the last (>= 1)
  bool body = true;        // stick figures and joint speeds
  bool side_view = false;  // a second row of stick figures seen from the left side
  bool hands = true;       // hand close-ups and finger closure
  bool face = true;        // face schematics and expression curves
  std::vector<PreviewSpan> spans;
  int width = 1500;  // pixels; the height follows from the rows shown
};

// The preview of `sequence` posed on `skeleton` (rest joints; positions in metres). Errors:
// kInvalidArgument for an empty sequence, key_frames < 1, nothing to show, or invalid
// sequence values (motion::validate_sequence's message).
Result<Figure> motion_preview(const motion::SmplxSequence& sequence,
                              const motion::Skeleton& skeleton,
                              const MotionPreviewOptions& options);

// The frames motion_preview shows: `count` evenly spaced over [0, num_frames), first and last
// included (fewer when the motion has fewer frames).
std::vector<int> preview_key_frames(int num_frames, int count);

// Mean rotation angle (radians) of a hand's 15 finger joints in `frame`: 0 for the flat rest
// hand, about 1 for a fist. `left` picks the hand.
double finger_closure(const motion::SmplxFrame& frame, bool left);

}  // namespace t2mx::plot
