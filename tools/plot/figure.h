// t2mx's plotting library: a Figure is a grid of Panels; a Panel has two titled axes (label and
// unit, linear or log-10, ranges from the data unless set) and draws, in data coordinates, line
// series, segments, points, shaded spans and text labels; named series appear in a legend.
// Rendering is Cairo's (an RGB image surface, PNG through cairo's encoder); everything else here
// is plain data, so callers (loss curves of t2mx-train, `data export` previews, later
// `t2mx generate --preview`) build figures without including Cairo.
//
// Ownership: a Figure owns its panels and their data (copies); rendering only reads them.
// Host-only (the runtime and its aarch64 build do not use it).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "runtime/core/result.h"

namespace t2mx::plot {

struct Color {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;  // each in [0, 1]
};
// The series palette (Tableau 10), cycled: distinct, and readable on white.
Color palette_color(int index);
Color with_alpha(Color color, double alpha);
inline constexpr Color kBlack{0.0, 0.0, 0.0, 1.0};
inline constexpr Color kGrey{0.45, 0.45, 0.45, 1.0};

enum class AxisScale { kLinear, kLog10 };

struct Axis {
  std::string label;  // "step"
  std::string unit;   // "nats": drawn as "label (unit)"; empty = no unit
  AxisScale scale = AxisScale::kLinear;
  // Shown range; NaN = from the data (linear: out to nice tick steps; log: 1/2/5 multiples).
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  bool ticks = true;  // false: no ticks, labels or grid (e.g. a skeleton's metres)

  std::string title() const { return unit.empty() ? label : label + " (" + unit + ")"; }
};

enum class LineStyle { kSolid, kDashed, kDotted };

// A polyline through (x[i], y[i]); a point that is not finite (or <= 0 on a log axis) breaks
// the line there.
struct LineSeries {
  std::string name;  // the legend entry; empty = not listed
  std::vector<double> x, y;
  Color color = palette_color(0);
  double width = 1.5;  // pixels
  LineStyle style = LineStyle::kSolid;
  bool markers = false;  // a dot at every point too
};

struct Segment {
  double x0, y0, x1, y1;
};
// Unconnected segments in one colour (bones of a skeleton, displacement arrows).
struct SegmentSet {
  std::string name;
  std::vector<Segment> segments;
  Color color = palette_color(0);
  double width = 2.0;
};

struct PointSet {
  std::string name;
  std::vector<double> x, y;
  Color color = palette_color(0);
  double radius = 2.5;  // pixels
};

// A shaded band over x in [x0, x1] (the full y range), e.g. when a label is active.
struct Span {
  double x0, x1;
  Color color = with_alpha(palette_color(0), 0.15);
  std::string text;  // written at the top of the band, clipped to it
};

enum class TextAnchor { kCenter, kLeft, kRight, kAbove, kBelow };
struct TextLabel {
  double x, y;  // data coordinates
  std::string text;
  Color color = kBlack;
  double size = 11.0;  // pixels
  TextAnchor anchor = TextAnchor::kCenter;
};

// kOutsideRight reserves a column right of the plot area (kLegendColumnWidth pixels), so the
// legend never hides data or span labels (time curves); the others sit inside the plot area.
enum class LegendPlace {
  kAuto,
  kTopLeft,
  kTopRight,
  kBottomLeft,
  kBottomRight,
  kOutsideRight,
  kNone
};
inline constexpr double kLegendColumnWidth = 130.0;

class Panel {
 public:
  std::string title;
  Axis x, y;
  // One data unit is as long on both axes (the ranges grow to fit the plot area): skeletons.
  bool equal_aspect = false;
  // kAuto: the corner whose legend box covers the fewest drawn points.
  LegendPlace legend = LegendPlace::kAuto;

  Panel& add(LineSeries series);
  Panel& add(SegmentSet segments);
  Panel& add(PointSet points);
  Panel& add(Span span);
  Panel& add(TextLabel label);

  const std::vector<LineSeries>& lines() const { return lines_; }
  const std::vector<SegmentSet>& segment_sets() const { return segment_sets_; }
  const std::vector<PointSet>& point_sets() const { return point_sets_; }
  const std::vector<Span>& spans() const { return spans_; }
  const std::vector<TextLabel>& texts() const { return texts_; }

 private:
  std::vector<LineSeries> lines_;
  std::vector<SegmentSet> segment_sets_;
  std::vector<PointSet> point_sets_;
  std::vector<Span> spans_;
  std::vector<TextLabel> texts_;
};

// Where a panel landed in the image and the data ranges it shows, after layout.
struct PanelLayout {
  double left = 0, top = 0, right = 0, bottom = 0;  // plot area, pixels (y grows downwards)
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;    // shown data ranges
  AxisScale x_scale = AxisScale::kLinear, y_scale = AxisScale::kLinear;
  // Pixel of a data point (log axes take log10; callers pass only plottable values).
  double pixel_x(double x) const;
  double pixel_y(double y) const;
};

// An owned 8-bit RGB image, row-major, top row first (what render() draws).
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 3
  // The colour at (x, y), 0xRRGGBB; 0 outside.
  std::uint32_t at(int x, int y) const;
};

class Figure {
 public:
  // A figure of width x height pixels divided into rows x columns equal cells.
  Figure(int width, int height, int rows = 1, int columns = 1);

  std::string title;  // drawn across the top (smaller, then cut with "...", if too wide)

  // A panel covering cells [row, row + row_span) x [column, column + column_span). The
  // reference stays valid until the next add_panel.
  Panel& add_panel(int row, int column, int row_span = 1, int column_span = 1);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t num_panels() const { return panels_.size(); }
  const Panel& panel(std::size_t index) const { return panels_[index].panel; }

  // The layout of panel `index` (in add_panel order) as render() draws it.
  PanelLayout layout(std::size_t index) const;

  // Draws the figure. Errors: kInvalidArgument naming the panel and series whose x and y
  // differ in length, a log axis with a set min or max <= 0, or a bad size / cell; kInternal
  // when Cairo fails.
  Result<RgbImage> render() const;
  // render() encoded as PNG (Cairo's encoder).
  Result<std::string> to_png() const;
  // to_png() written to `path` atomically (platform/atomic_file.h); kIoError names the path.
  Status write_png(const std::string& path) const;

 private:
  struct Placed {
    Panel panel;
    int row, column, row_span, column_span;
  };
  Status check() const;

  int width_, height_, rows_, columns_;
  std::vector<Placed> panels_;
};

}  // namespace t2mx::plot
