// The figure model: panels, their series, checks and layout (drawing is figure_render.cc).
#include "tools/plot/figure.h"

#include <algorithm>

#include "platform/atomic_file.h"
#include "tools/plot/axis_ticks.h"
#include "tools/plot/figure_layout.h"

namespace t2mx::plot {
namespace {

constexpr Color kPalette[] = {{0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173},
                              {0.839, 0.153, 0.157}, {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
                              {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498}, {0.737, 0.741, 0.133},
                              {0.090, 0.745, 0.812}};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

bool plottable(double v, AxisScale scale) {
  return std::isfinite(v) && (scale == AxisScale::kLinear || v > 0.0);
}

// Every value the panel draws along one axis (x when `along_x`), that the axis can show.
std::vector<double> axis_values(const Panel& p, bool along_x) {
  const AxisScale scale = along_x ? p.x.scale : p.y.scale;
  std::vector<double> values;
  const auto take = [&](double v) {
    if (plottable(v, scale)) values.push_back(v);
  };
  for (const LineSeries& line : p.lines()) {
    for (double v : along_x ? line.x : line.y) take(v);
  }
  for (const PointSet& points : p.point_sets()) {
    for (double v : along_x ? points.x : points.y) take(v);
  }
  for (const SegmentSet& set : p.segment_sets()) {
    for (const Segment& s : set.segments) {
      take(along_x ? s.x0 : s.y0);
      take(along_x ? s.x1 : s.y1);
    }
  }
  for (const TextLabel& t : p.texts()) take(along_x ? t.x : t.y);
  if (along_x) {
    for (const Span& s : p.spans()) {
      take(s.x0);
      take(s.x1);
    }
  }
  return values;
}

// The shown range of one axis: the set min/max, else the data's, padded.
AxisRange axis_range(const Axis& axis, const std::vector<double>& values, double pixels) {
  double lo = std::isfinite(axis.min) ? axis.min : std::numeric_limits<double>::infinity();
  double hi = std::isfinite(axis.max) ? axis.max : -std::numeric_limits<double>::infinity();
  if (!std::isfinite(axis.min) || !std::isfinite(axis.max)) {
    double data_lo = std::numeric_limits<double>::infinity();
    double data_hi = -std::numeric_limits<double>::infinity();
    for (double v : values) {
      data_lo = std::min(data_lo, v);
      data_hi = std::max(data_hi, v);
    }
    if (!std::isfinite(data_lo)) {  // nothing to show: a unit range
      data_lo = axis.scale == AxisScale::kLog10 ? 1.0 : 0.0;
      data_hi = axis.scale == AxisScale::kLog10 ? 10.0 : 1.0;
    }
    AxisRange padded;
    if (axis.scale == AxisScale::kLog10) {
      padded = padded_log_range(data_lo, data_hi);
    } else if (axis.ticks) {
      padded = padded_linear_range(data_lo, data_hi, tick_target(pixels));
    } else {
      const double margin = data_hi > data_lo ? 0.05 * (data_hi - data_lo) : 0.5;
      padded = {data_lo - margin, data_hi + margin};
    }
    if (!std::isfinite(axis.min)) lo = padded.lo;
    if (!std::isfinite(axis.max)) hi = padded.hi;
  }
  if (!(hi > lo)) {
    hi = axis.scale == AxisScale::kLog10 ? lo * 10.0 : lo + 1.0;
  }
  return {lo, hi};
}

double axis_position(double v, AxisScale scale) {
  return scale == AxisScale::kLog10 ? std::log10(v) : v;
}

}  // namespace

Color palette_color(int index) {
  const int i = ((index % kPaletteSize) + kPaletteSize) % kPaletteSize;
  return kPalette[i];
}

Color with_alpha(Color color, double alpha) {
  color.a = alpha;
  return color;
}

Panel& Panel::add(LineSeries series) {
  lines_.push_back(std::move(series));
  return *this;
}
Panel& Panel::add(SegmentSet segments) {
  segment_sets_.push_back(std::move(segments));
  return *this;
}
Panel& Panel::add(PointSet points) {
  point_sets_.push_back(std::move(points));
  return *this;
}
Panel& Panel::add(Span span) {
  spans_.push_back(std::move(span));
  return *this;
}
Panel& Panel::add(TextLabel label) {
  texts_.push_back(std::move(label));
  return *this;
}

double PanelLayout::pixel_x(double x) const {
  const double lo = axis_position(x_lo, x_scale), hi = axis_position(x_hi, x_scale);
  return left + (axis_position(x, x_scale) - lo) / (hi - lo) * (right - left);
}

double PanelLayout::pixel_y(double y) const {
  const double lo = axis_position(y_lo, y_scale), hi = axis_position(y_hi, y_scale);
  return bottom - (axis_position(y, y_scale) - lo) / (hi - lo) * (bottom - top);
}

std::uint32_t RgbImage::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return 0;
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return (std::uint32_t{pixels[i]} << 16) | (std::uint32_t{pixels[i + 1]} << 8) | pixels[i + 2];
}

Figure::Figure(int width, int height, int rows, int columns)
    : width_(width), height_(height), rows_(rows), columns_(columns) {}

Panel& Figure::add_panel(int row, int column, int row_span, int column_span) {
  panels_.push_back(Placed{Panel{}, row, column, row_span, column_span});
  return panels_.back().panel;
}

PanelLayout Figure::layout(std::size_t index) const {
  const Placed& placed = panels_[index];
  const Panel& p = placed.panel;
  const CellBox cell = cell_box(width_, height_, rows_, columns_, !title.empty(), placed.row,
                                placed.column, placed.row_span, placed.column_span);
  const Margins m = panel_margins(p);
  PanelLayout layout;
  layout.left = cell.left + m.left;
  layout.right = std::max(layout.left + 1.0, cell.right - m.right);
  layout.top = cell.top + m.top;
  layout.bottom = std::max(layout.top + 1.0, cell.bottom - m.bottom);
  layout.x_scale = p.x.scale;
  layout.y_scale = p.y.scale;
  const AxisRange xr = axis_range(p.x, axis_values(p, true), layout.right - layout.left);
  const AxisRange yr = axis_range(p.y, axis_values(p, false), layout.bottom - layout.top);
  layout.x_lo = xr.lo;
  layout.x_hi = xr.hi;
  layout.y_lo = yr.lo;
  layout.y_hi = yr.hi;
  if (p.equal_aspect && p.x.scale == AxisScale::kLinear && p.y.scale == AxisScale::kLinear) {
    // Grow the range that has fewer data units per pixel until both match, about its centre.
    const double w = layout.right - layout.left, h = layout.bottom - layout.top;
    const double per_pixel = std::max((xr.hi - xr.lo) / w, (yr.hi - yr.lo) / h);
    const double xc = 0.5 * (xr.lo + xr.hi), yc = 0.5 * (yr.lo + yr.hi);
    layout.x_lo = xc - 0.5 * per_pixel * w;
    layout.x_hi = xc + 0.5 * per_pixel * w;
    layout.y_lo = yc - 0.5 * per_pixel * h;
    layout.y_hi = yc + 0.5 * per_pixel * h;
  }
  return layout;
}

Status Figure::check() const {
  if (width_ < 16 || height_ < 16 || width_ > 16384 || height_ > 16384) {
    return Status::error(StatusCode::kInvalidArgument, "figure size %dx%d outside 16..16384",
                         width_, height_);
  }
  if (rows_ < 1 || columns_ < 1) {
    return Status::error(StatusCode::kInvalidArgument, "figure grid %dx%d: rows and columns >= 1",
                         rows_, columns_);
  }
  for (std::size_t i = 0; i < panels_.size(); ++i) {
    const Placed& placed = panels_[i];
    const Panel& p = placed.panel;
    if (placed.row < 0 || placed.column < 0 || placed.row_span < 1 || placed.column_span < 1 ||
        placed.row + placed.row_span > rows_ || placed.column + placed.column_span > columns_) {
      return Status::error(StatusCode::kInvalidArgument,
                           "panel %zu ('%s'): cells [%d+%d, %d+%d] outside the %dx%d grid", i,
                           p.title.c_str(), placed.row, placed.row_span, placed.column,
                           placed.column_span, rows_, columns_);
    }
    for (const LineSeries& line : p.lines()) {
      if (line.x.size() != line.y.size()) {
        return Status::error(StatusCode::kInvalidArgument,
                             "panel %zu ('%s') line '%s': %zu x values, %zu y values", i,
                             p.title.c_str(), line.name.c_str(), line.x.size(), line.y.size());
      }
    }
    for (const PointSet& points : p.point_sets()) {
      if (points.x.size() != points.y.size()) {
        return Status::error(StatusCode::kInvalidArgument,
                             "panel %zu ('%s') points '%s': %zu x values, %zu y values", i,
                             p.title.c_str(), points.name.c_str(), points.x.size(),
                             points.y.size());
      }
    }
    for (const Axis* axis : {&p.x, &p.y}) {
      if (axis->scale == AxisScale::kLog10 && ((std::isfinite(axis->min) && axis->min <= 0.0) ||
                                               (std::isfinite(axis->max) && axis->max <= 0.0))) {
        return Status::error(StatusCode::kInvalidArgument,
                             "panel %zu ('%s') axis '%s': a log axis needs min and max > 0", i,
                             p.title.c_str(), axis->label.c_str());
      }
    }
  }
  return Status::success();
}

Status Figure::write_png(const std::string& path) const {
  T2MX_ASSIGN_OR_RETURN(const std::string png, to_png());
  return platform::write_file_atomically(path, png.data(), png.size());
}

}  // namespace t2mx::plot
