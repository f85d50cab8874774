// The motion preview figure (see motion_preview.h).
#include "tools/plot/motion_preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/rotation.h"

namespace t2mx::plot {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Grid units (rows of kUnitPixels) of each kind of row.
constexpr int kUnitPixels = 20;
constexpr int kBodyUnits = 13;
constexpr int kHandUnits = 10;
constexpr int kFaceUnits = 8;
constexpr int kCurveUnits = 10;
// The body is seen from the front-left: the camera turned this far from +Z towards +X, so leg
// swings (along Z) show beside the arms.
constexpr double kBodyViewYaw = 40.0 * kPi / 180.0;
// Hands are seen in their wrist's frame, tilted this far about X so the fingers (at different
// Z in the rest hand) do not hide each other while their curl (in the X-Y plane) stays visible.
constexpr double kHandViewTilt = 35.0 * kPi / 180.0;

const Color kLeftColor{0.122, 0.467, 0.706};
const Color kRightColor{0.839, 0.153, 0.157};
const Color kCentreColor{0.25, 0.25, 0.25};

struct Posed {
  float rotations[motion::kNumJoints][9];
  float positions[motion::kNumJoints][3];
};

std::vector<Posed> pose_sequence(const motion::SmplxSequence& sequence,
                                 const motion::Skeleton& skeleton) {
  std::vector<Posed> posed(sequence.frames.size());
  for (std::size_t f = 0; f < sequence.frames.size(); ++f) {
    float pose[motion::kNumJoints][3];
    float local[motion::kNumJoints][9];
    motion::frame_to_full_pose(sequence.frames[f], pose);
    motion::pose_to_local_rotations(pose, local);
    motion::forward_kinematics(skeleton, local, sequence.frames[f].translation, posed[f].rotations,
                               posed[f].positions);
  }
  return posed;
}

// 1 for the left side's joints, 2 for the right's, 0 for the centre line (by SMPL-X name).
int side_of(int joint) {
  const char* name = motion::kSmplxJointNames[joint];
  if (std::strncmp(name, "left_", 5) == 0) return 1;
  if (std::strncmp(name, "right_", 6) == 0) return 2;
  return 0;
}

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f s", seconds);
  return text;
}

// The labels of `track` active at `seconds`, joined (empty when none).
std::string active_labels(const MotionPreviewOptions& options, PreviewTrack track, double seconds) {
  std::string text;
  for (const PreviewSpan& span : options.spans) {
    if (span.track != track || seconds < span.begin_seconds || seconds >= span.end_seconds) {
      continue;
    }
    if (text.find(span.text) != std::string::npos) continue;
    text += (text.empty() ? "" : ", ") + span.text;
  }
  return text;
}

std::string frame_title(const MotionPreviewOptions& options, PreviewTrack track, double seconds) {
  const std::string labels = active_labels(options, track, seconds);
  return labels.empty() ? seconds_text(seconds) : seconds_text(seconds) + ": " + labels;
}

// The side view: the camera on the body's left (+X), looking along -X, forward (+Z) to the right.
constexpr double kSideViewYaw = 90.0 * kPi / 180.0;

// Screen coordinates of the body view: right vector of the camera turned `yaw` from +Z towards
// +X, and height.
double body_u(const float p[3], const float centre[3], double yaw) {
  return std::cos(yaw) * (p[0] - centre[0]) - std::sin(yaw) * (p[2] - centre[2]);
}

// `legend`: name the sides (the first key frame's panel carries the legend); `yaw`: the view.
void draw_body(const Posed& posed, bool legend, double yaw, Panel* panel) {
  const float* centre = posed.positions[0];
  SegmentSet sides[3];  // centre, left, right
  const Color colors[3] = {kCentreColor, kLeftColor, kRightColor};
  const char* names[3] = {"centre", "left side", "right side"};
  for (int s = 0; s < 3; ++s) {
    sides[s].color = colors[s];
    sides[s].width = 3.0;
    if (legend && s > 0) sides[s].name = names[s];
  }
  SegmentSet fingers;
  fingers.color = with_alpha(kCentreColor, 0.8);
  fingers.width = 1.0;
  for (int j = 1; j < motion::kNumJoints; ++j) {
    if (j == motion::kLeftEyeJoint || j == motion::kRightEyeJoint) continue;
    const int parent = motion::kSmplxParents[j];
    const float* a = posed.positions[parent];
    const float* b = posed.positions[j];
    const Segment segment{body_u(a, centre, yaw), a[1], body_u(b, centre, yaw), b[1]};
    if (j >= motion::kLeftHandFirstJoint) {
      fingers.segments.push_back(segment);
    } else {
      sides[side_of(j)].segments.push_back(segment);
    }
  }
  // The head: a 10 cm circle around a point 9 cm above the head joint, in the head's frame.
  const float up[3] = {0.0f, 0.09f, 0.015f};
  float offset[3];
  motion::rotate(posed.rotations[15], up, offset);
  const float head[3] = {posed.positions[15][0] + offset[0], posed.positions[15][1] + offset[1],
                         posed.positions[15][2] + offset[2]};
  LineSeries outline;
  outline.color = kCentreColor;
  outline.width = 2.0;
  for (int i = 0; i <= 32; ++i) {
    const double a = 2.0 * kPi * i / 32.0;
    outline.x.push_back(body_u(head, centre, yaw) + 0.1 * std::cos(a));
    outline.y.push_back(head[1] + 0.1 * std::sin(a));
  }
  SegmentSet ground;
  ground.color = kGrey;
  ground.width = 1.0;
  ground.segments.push_back({-1.0, 0.0, 1.0, 0.0});
  panel->add(ground);
  for (SegmentSet& s : sides) panel->add(s);
  panel->add(fingers);
  panel->add(outline);
}

// A point of a hand in its wrist's frame, tilted for the view; u outwards from the wrist.
void hand_view(const Posed& posed, int wrist, const float p[3], double u_offset, double* u,
               double* v) {
  const float d[3] = {p[0] - posed.positions[wrist][0], p[1] - posed.positions[wrist][1],
                      p[2] - posed.positions[wrist][2]};
  float local[3];
  motion::rotate_transposed(posed.rotations[wrist], d, local);
  *u = local[0] + u_offset;
  *v = local[1] * std::cos(kHandViewTilt) + local[2] * std::sin(kHandViewTilt);
}

// `legend`: name the fingers (the first key frame's panel carries the legend).
void draw_hands(const Posed& posed, const motion::Skeleton& skeleton, bool legend, Panel* panel) {
  // index, middle, pinky, ring, thumb: three joints each from the hand's first joint.
  const Color finger_colors[5] = {palette_color(1), palette_color(2), palette_color(4),
                                  palette_color(0), palette_color(3)};
  const char* finger_names[5] = {"index", "middle", "pinky", "ring", "thumb"};
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const int wrist = left ? 20 : 21;
    const int first = left ? motion::kLeftHandFirstJoint : motion::kRightHandFirstJoint;
    const double offset = left ? 0.015 : -0.015;
    for (int finger = 0; finger < 5; ++finger) {
      SegmentSet bones;
      bones.color = finger_colors[finger];
      bones.width = 2.5;
      if (legend && left) bones.name = finger_names[finger];
      const int j1 = first + 3 * finger;
      double u0, v0, u1, v1;
      hand_view(posed, wrist, posed.positions[wrist], offset, &u0, &v0);
      for (int k = 0; k < 3; ++k) {
        hand_view(posed, wrist, posed.positions[j1 + k], offset, &u1, &v1);
        bones.segments.push_back({u0, v0, u1, v1});
        u0 = u1;
        v0 = v1;
      }
      // The fingertip: the last bone's rest length (80 %) along the last joint's rotation.
      const int j3 = j1 + 2;
      const float rest_bone[3] = {
          0.8f * (skeleton.rest_joints[j3][0] - skeleton.rest_joints[j3 - 1][0]),
          0.8f * (skeleton.rest_joints[j3][1] - skeleton.rest_joints[j3 - 1][1]),
          0.8f * (skeleton.rest_joints[j3][2] - skeleton.rest_joints[j3 - 1][2])};
      float world_bone[3];
      motion::rotate(posed.rotations[j3], rest_bone, world_bone);
      const float tip[3] = {posed.positions[j3][0] + world_bone[0],
                            posed.positions[j3][1] + world_bone[1],
                            posed.positions[j3][2] + world_bone[2]};
      hand_view(posed, wrist, tip, offset, &u1, &v1);
      bones.segments.push_back({u0, v0, u1, v1});
      panel->add(bones);
    }
    PointSet wrist_point;
    wrist_point.color = left ? kLeftColor : kRightColor;
    wrist_point.radius = 4.0;
    double u, v;
    hand_view(posed, wrist, posed.positions[wrist], offset, &u, &v);
    wrist_point.x = {u};
    wrist_point.y = {v};
    panel->add(wrist_point);
    panel->add(TextLabel{left ? 0.11 : -0.11, 0.085, left ? "left" : "right", kGrey, 10.0,
                         TextAnchor::kCenter});
  }
}

// The stand-in rig's expression components (converter/rig/standin_rig.h).
constexpr const char* kExpressionNames[5] = {"smile", "frown", "jaw_open", "brows_up",
                                             "eyes_closed"};

void draw_face(const motion::SmplxFrame& frame, Panel* panel) {
  const double smile = frame.expression[0], frown = frame.expression[1];
  const double jaw_open = frame.expression[2], brows = frame.expression[3];
  const double eyes_closed = frame.expression[4];
  const double jaw =
      std::sqrt(frame.jaw_pose[0] * frame.jaw_pose[0] + frame.jaw_pose[1] * frame.jaw_pose[1] +
                frame.jaw_pose[2] * frame.jaw_pose[2]);
  const auto ellipse = [](double cx, double cy, double rx, double ry, Color c, double width) {
    LineSeries line;
    line.color = c;
    line.width = width;
    for (int i = 0; i <= 40; ++i) {
      const double a = 2.0 * kPi * i / 40.0;
      line.x.push_back(cx + rx * std::cos(a));
      line.y.push_back(cy + ry * std::sin(a));
    }
    return line;
  };
  panel->add(ellipse(0.0, 0.0, 0.8, 1.0, kCentreColor, 2.0));
  // Eyes: open by (1 - eyes_closed), wider when it is negative.
  const double eye_h = std::max(0.012, 0.11 * (1.0 - std::clamp(eyes_closed, -0.8, 1.0)));
  for (double side : {-1.0, 1.0}) {
    panel->add(ellipse(0.32 * side, 0.2, 0.13, eye_h, kCentreColor, 1.5));
    // Brows: raised by brows_up, inner ends pulled down by frown.
    const double y = 0.46 + 0.25 * brows;
    LineSeries brow;
    brow.color = kCentreColor;
    brow.width = 2.5;
    brow.x = {0.14 * side, 0.48 * side};
    brow.y = {y - 0.1 * frown, y + 0.02 * frown};
    panel->add(brow);
  }
  // Mouth: corners up with smile, down with frown; the lower lip drops as the jaw opens.
  const double corner = -0.45 + 0.22 * smile - 0.2 * frown;
  const double upper = -0.42 - 0.02 * smile;
  const double lower = upper - 0.03 - 0.6 * std::min(jaw, 0.6) - 0.25 * std::max(jaw_open, 0.0);
  LineSeries top, bottom;
  top.color = bottom.color = kRightColor;
  top.width = bottom.width = 2.5;
  for (int i = 0; i <= 16; ++i) {
    const double s = -1.0 + 2.0 * i / 16.0;  // -1 .. 1 across the mouth
    const double w = 1.0 - s * s;            // 0 at the corners, 1 in the middle
    top.x.push_back(0.32 * s);
    bottom.x.push_back(0.32 * s);
    top.y.push_back(corner * (1.0 - w) + upper * w);
    bottom.y.push_back(corner * (1.0 - w) + (lower - 0.06 * smile) * w);
  }
  panel->add(top);
  panel->add(bottom);
}

double joint_speed(const std::vector<Posed>& posed, int joint, std::size_t f, double fps) {
  const std::size_t a = std::min(f, posed.size() - 2), b = a + 1;
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = posed[b].positions[joint][k] - posed[a].positions[joint][k];
    sum += d * d;
  }
  return std::sqrt(sum) * fps;
}

Color span_color(const std::string& text) {
  // One colour per label name (its part before ':'), so the same label looks the same.
  const std::string name = text.substr(0, text.find(':'));
  std::uint32_t hash = 2166136261u;
  for (char c : name) hash = (hash ^ static_cast<unsigned char>(c)) * 16777619u;
  return with_alpha(palette_color(static_cast<int>(hash % 10)), 0.16);
}

// A panel that shows a picture rather than a plot: one metre is as long on both axes, no ticks,
// the view [x_min, x_max] x [y_min, y_max].
void show_picture(Panel* p, double x_min, double x_max, double y_min, double y_max,
                  LegendPlace legend) {
  p->equal_aspect = true;
  p->x.ticks = p->y.ticks = false;
  p->x.min = x_min;
  p->x.max = x_max;
  p->y.min = y_min;
  p->y.max = y_max;
  p->legend = legend;
}

void add_spans(const MotionPreviewOptions& options, PreviewTrack track,
               const std::vector<double>& key_times, double duration, Panel* panel) {
  // Spans of one time range become one band naming them all (a gesture of both hands is a
  // label per hand), so their texts do not overprint each other.
  std::vector<PreviewSpan> merged;
  for (const PreviewSpan& span : options.spans) {
    if (span.track != track) continue;
    bool joined = false;
    for (PreviewSpan& m : merged) {
      if (m.begin_seconds == span.begin_seconds && m.end_seconds == span.end_seconds) {
        m.text += ", " + span.text;
        joined = true;
        break;
      }
    }
    if (!joined) merged.push_back(span);
  }
  for (const PreviewSpan& span : merged) {
    panel->add(Span{span.begin_seconds, span.end_seconds, span_color(span.text), span.text});
  }
  // The key frames shown above, as thin grey marks.
  const double half = 0.002 * std::max(duration, 1e-3);
  for (double t : key_times) panel->add(Span{t - half, t + half, with_alpha(kGrey, 0.3), ""});
}

Axis time_axis(double duration) {
  Axis axis;
  axis.label = "time";
  axis.unit = "s";
  axis.min = 0.0;
  axis.max = std::max(duration, 1e-3);
  return axis;
}

}  // namespace

std::vector<int> preview_key_frames(int num_frames, int count) {
  std::vector<int> frames;
  if (num_frames <= 0 || count <= 0) return frames;
  count = std::min(count, num_frames);
  for (int i = 0; i < count; ++i) {
    const int f = count == 1 ? 0
                             : static_cast<int>(std::lround(static_cast<double>(i) *
                                                            (num_frames - 1) / (count - 1)));
    if (frames.empty() || frames.back() != f) frames.push_back(f);
  }
  return frames;
}

double finger_closure(const motion::SmplxFrame& frame, bool left) {
  const float(*pose)[3] = left ? frame.left_hand_pose : frame.right_hand_pose;
  double sum = 0.0;
  for (int j = 0; j < motion::kJointsPerHand; ++j) {
    sum += std::sqrt(pose[j][0] * pose[j][0] + pose[j][1] * pose[j][1] + pose[j][2] * pose[j][2]);
  }
  return sum / motion::kJointsPerHand;
}

Result<Figure> motion_preview(const motion::SmplxSequence& sequence,
                              const motion::Skeleton& skeleton,
                              const MotionPreviewOptions& options) {
  T2MX_RETURN_IF_ERROR(motion::validate_sequence(sequence.view()));
  if (sequence.frames.size() < 2) {
    return Status::error(StatusCode::kInvalidArgument,
                         "motion preview: the sequence has %zu frames (at least 2)",
                         sequence.frames.size());
  }
  if (options.key_frames < 1 || (!options.body && !options.hands && !options.face)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "motion preview: key_frames %d, and body, hands or face must be shown",
                         options.key_frames);
  }
  const std::vector<Posed> posed = pose_sequence(sequence, skeleton);
  const double fps = sequence.fps;
  const int n = static_cast<int>(sequence.frames.size());
  const double duration = (n - 1) / fps;
  const std::vector<int> keys = preview_key_frames(n, options.key_frames);
  std::vector<double> key_times;
  for (int f : keys) key_times.push_back(f / fps);
  const int columns = static_cast<int>(keys.size());

  int units = 0;
  if (options.body) units += kBodyUnits + kCurveUnits;
  if (options.body && options.side_view) units += kBodyUnits;
  if (options.hands) units += kHandUnits + kCurveUnits;
  if (options.face) units += kFaceUnits + kCurveUnits;
  Figure figure(options.width, units * kUnitPixels + (options.title.empty() ? 0 : 30), units,
                columns);
  figure.title = options.title;
  int row = 0;
  // The body rows: from the front-left, and (side_view) from the left side.
  for (int view = 0; options.body && view < (options.side_view ? 2 : 1); ++view) {
    for (int c = 0; c < columns; ++c) {
      Panel& p = figure.add_panel(row, c, kBodyUnits, 1);
      p.title = view == 0 ? frame_title(options, PreviewTrack::kBody, key_times[c])
                          : "side, " + seconds_text(key_times[c]);
      show_picture(&p, -0.75, 0.75, -0.05, 2.05, LegendPlace::kTopLeft);
      draw_body(posed[keys[c]], c == 0 && view == 0, view == 0 ? kBodyViewYaw : kSideViewYaw, &p);
    }
    row += kBodyUnits;
  }
  if (options.hands) {
    for (int c = 0; c < columns; ++c) {
      Panel& p = figure.add_panel(row, c, kHandUnits, 1);
      p.title = frame_title(options, PreviewTrack::kHand, key_times[c]);
      // y from -0.2: room below the fingers for the first panel's legend
      show_picture(&p, -0.23, 0.23, -0.2, 0.1, LegendPlace::kBottomLeft);
      draw_hands(posed[keys[c]], skeleton, c == 0, &p);
    }
    row += kHandUnits;
  }
  if (options.face) {
    for (int c = 0; c < columns; ++c) {
      Panel& p = figure.add_panel(row, c, kFaceUnits, 1);
      p.title = frame_title(options, PreviewTrack::kFace, key_times[c]);
      show_picture(&p, -0.9, 0.9, -1.05, 1.05, LegendPlace::kNone);
      draw_face(sequence.frames[keys[c]], &p);
    }
    row += kFaceUnits;
  }
  std::vector<double> times(n);
  for (int f = 0; f < n; ++f) times[f] = f / fps;
  if (options.body) {
    Panel& p = figure.add_panel(row, 0, kCurveUnits, columns);
    p.title = "joint speed (jitter shows as spikes)";
    p.legend = LegendPlace::kOutsideRight;
    p.x = time_axis(duration);
    p.y.label = "speed";
    p.y.unit = "m/s";
    add_spans(options, PreviewTrack::kBody, key_times, duration, &p);
    const struct {
      int joint;
      const char* name;
      Color color;
    } joints[] = {{0, "pelvis", kCentreColor},
                  {20, "left wrist", kLeftColor},
                  {21, "right wrist", kRightColor}};
    for (const auto& j : joints) {
      LineSeries line;
      line.name = j.name;
      line.color = j.color;
      line.x = times;
      for (int f = 0; f < n; ++f) line.y.push_back(joint_speed(posed, j.joint, f, fps));
      p.add(line);
    }
    row += kCurveUnits;
  }
  if (options.hands) {
    Panel& p = figure.add_panel(row, 0, kCurveUnits, columns);
    p.title = "finger closure (mean finger joint angle)";
    p.legend = LegendPlace::kOutsideRight;
    p.x = time_axis(duration);
    p.y.label = "angle";
    p.y.unit = "degrees";
    add_spans(options, PreviewTrack::kHand, key_times, duration, &p);
    for (const bool left : {true, false}) {
      LineSeries line;
      line.name = left ? "left hand" : "right hand";
      line.color = left ? kLeftColor : kRightColor;
      line.x = times;
      for (int f = 0; f < n; ++f) {
        line.y.push_back(finger_closure(sequence.frames[f], left) * 180.0 / kPi);
      }
      p.add(line);
    }
    row += kCurveUnits;
  }
  if (options.face) {
    Panel& p = figure.add_panel(row, 0, kCurveUnits, columns);
    p.title = "expression (stand-in rig blend-shape weights)";
    p.legend = LegendPlace::kOutsideRight;
    p.x = time_axis(duration);
    p.y.label = "weight";
    add_spans(options, PreviewTrack::kFace, key_times, duration, &p);
    for (int k = 0; k < 5; ++k) {
      LineSeries line;
      line.name = kExpressionNames[k];
      line.color = palette_color(k == 0 ? 3 : k == 1 ? 0 : k == 2 ? 2 : k == 3 ? 1 : 4);
      line.x = times;
      for (int f = 0; f < n; ++f) line.y.push_back(sequence.frames[f].expression[k]);
      p.add(line);
    }
  }
  return figure;
}

}  // namespace t2mx::plot
