// Drawing a Figure with Cairo (the only file of tools/plot that includes it): per panel, spans,
// grid and ticks, the frame, the data clipped to the plot area, axis and panel titles, legend.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "tools/plot/axis_ticks.h"
#include "tools/plot/figure.h"
#include "tools/plot/figure_layout.h"

namespace t2mx::plot {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr Color kGrid{0.88, 0.88, 0.88, 1.0};
constexpr Color kFrame{0.15, 0.15, 0.15, 1.0};

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

void set_color(cairo_t* cr, const Color& c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

void set_font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

// Draws `text` with its anchor point at (x, y): horizontally by `h` (0 left, 0.5 centre, 1
// right), vertically by `v` (0: y is the top of capitals, 0.5 their middle, 1 the baseline).
void draw_text(cairo_t* cr, const std::string& text, double x, double y, double h, double v) {
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  const double cap = font.ascent * 0.75;  // DejaVu's cap height is ~0.73 of its ascent
  cairo_move_to(cr, x - h * text_width(cr, text), y + (1.0 - v) * cap);
  cairo_show_text(cr, text.c_str());
}

// Draws `text` centred at (x, y) within `max_width`: at `size`, smaller (down to 70 %) if it does
// not fit, and cut with "..." if it still does not.
void draw_fitted_text(cairo_t* cr, std::string text, double x, double y, double max_width,
                      double size, bool bold) {
  set_font(cr, size, bold);
  const double width = text_width(cr, text);
  if (width > max_width && max_width > 0.0) {
    set_font(cr, std::max(0.7 * size, size * max_width / width), bold);
    while (text.size() > 4 && text_width(cr, text) > max_width) {
      text.resize(text.size() - 4);
      // Never cut inside a UTF-8 sequence.
      while (!text.empty() && (static_cast<unsigned char>(text.back()) & 0xc0) == 0x80) {
        text.pop_back();
      }
      text += "...";
    }
  }
  draw_text(cr, text, x, y, 0.5, 1.0);
}

void set_dash(cairo_t* cr, LineStyle style, double width) {
  if (style == LineStyle::kDashed) {
    const double dashes[] = {5.0 * std::max(1.0, width * 0.7), 3.0 * std::max(1.0, width * 0.7)};
    cairo_set_dash(cr, dashes, 2, 0.0);
  } else if (style == LineStyle::kDotted) {
    const double dashes[] = {1.0, 2.5 * std::max(1.0, width)};
    cairo_set_dash(cr, dashes, 2, 0.0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

bool plottable(double v, AxisScale scale) {
  return std::isfinite(v) && (scale == AxisScale::kLinear || v > 0.0);
}

std::vector<Tick> ticks_of(const Axis& axis, double lo, double hi, double pixels) {
  if (!axis.ticks) return {};
  return axis.scale == AxisScale::kLog10 ? log_ticks(lo, hi)
                                         : linear_ticks(lo, hi, tick_target(pixels));
}

struct LegendEntry {
  std::string name;
  Color color;
  double width;
  LineStyle style;
  bool line, dot;
};

std::vector<LegendEntry> legend_entries(const Panel& p) {
  std::vector<LegendEntry> entries;
  for (const LineSeries& l : p.lines()) {
    if (!l.name.empty()) entries.push_back({l.name, l.color, l.width, l.style, true, l.markers});
  }
  for (const SegmentSet& s : p.segment_sets()) {
    if (!s.name.empty())
      entries.push_back({s.name, s.color, s.width, LineStyle::kSolid, true, false});
  }
  for (const PointSet& s : p.point_sets()) {
    if (!s.name.empty()) entries.push_back({s.name, s.color, 1.0, LineStyle::kSolid, false, true});
  }
  return entries;
}

// How many of the panel's drawn points fall inside a box (to place the legend where it hides
// the least).
int points_inside(const Panel& p, const PanelLayout& layout, double x0, double y0, double x1,
                  double y1) {
  int count = 0;
  const auto test = [&](double x, double y) {
    if (!plottable(x, layout.x_scale) || !plottable(y, layout.y_scale)) return;
    const double px = layout.pixel_x(x), py = layout.pixel_y(y);
    count += px >= x0 && px <= x1 && py >= y0 && py <= y1;
  };
  for (const LineSeries& l : p.lines()) {
    for (std::size_t i = 0; i < l.x.size(); ++i) test(l.x[i], l.y[i]);
  }
  for (const PointSet& s : p.point_sets()) {
    for (std::size_t i = 0; i < s.x.size(); ++i) test(s.x[i], s.y[i]);
  }
  for (const SegmentSet& s : p.segment_sets()) {
    for (const Segment& g : s.segments) {
      test(g.x0, g.y0);
      test(g.x1, g.y1);
    }
  }
  return count;
}

void draw_legend(cairo_t* cr, const Panel& p, const PanelLayout& layout) {
  if (p.legend == LegendPlace::kNone) return;
  const std::vector<LegendEntry> entries = legend_entries(p);
  if (entries.empty()) return;
  set_font(cr, kLegendTextSize);
  double text_w = 0.0;
  for (const LegendEntry& e : entries) text_w = std::max(text_w, text_width(cr, e.name));
  const double row_h = kLegendTextSize + 5.0, sample_w = 24.0, pad = 6.0;
  const double box_w = pad + sample_w + 6.0 + text_w + pad;
  const double box_h = pad + row_h * static_cast<double>(entries.size()) + pad - 4.0;
  const double inset = 6.0;
  struct Corner {
    LegendPlace place;
    double x, y;
  };
  const Corner corners[] = {
      {LegendPlace::kTopRight, layout.right - inset - box_w, layout.top + inset},
      {LegendPlace::kTopLeft, layout.left + inset, layout.top + inset},
      {LegendPlace::kBottomRight, layout.right - inset - box_w, layout.bottom - inset - box_h},
      {LegendPlace::kBottomLeft, layout.left + inset, layout.bottom - inset - box_h}};
  Corner chosen = corners[0];
  if (p.legend == LegendPlace::kOutsideRight) {
    chosen = {LegendPlace::kOutsideRight, layout.right + 10.0, layout.top};
  } else if (p.legend == LegendPlace::kAuto) {
    int fewest = -1;
    for (const Corner& c : corners) {
      const int n = points_inside(p, layout, c.x, c.y, c.x + box_w, c.y + box_h);
      if (fewest < 0 || n < fewest) {
        fewest = n;
        chosen = c;
      }
    }
  } else {
    for (const Corner& c : corners) {
      if (c.place == p.legend) chosen = c;
    }
  }
  cairo_save(cr);
  cairo_rectangle(cr, chosen.x, chosen.y, box_w, box_h);
  set_color(cr, {1.0, 1.0, 1.0, 0.9});
  cairo_fill_preserve(cr);
  set_color(cr, {0.6, 0.6, 0.6, 1.0});
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = chosen.y + pad + row_h * (static_cast<double>(i) + 0.5) - 2.0;
    const double sx = chosen.x + pad;
    set_color(cr, e.color);
    if (e.line) {
      cairo_set_line_width(cr, std::max(e.width, 1.5));
      set_dash(cr, e.style, e.width);
      cairo_move_to(cr, sx, cy);
      cairo_line_to(cr, sx + sample_w, cy);
      cairo_stroke(cr);
      set_dash(cr, LineStyle::kSolid, 1.0);
    }
    if (e.dot) {
      cairo_arc(cr, sx + 0.5 * sample_w, cy, 3.0, 0.0, 2.0 * kPi);
      cairo_fill(cr);
    }
    set_color(cr, kBlack);
    draw_text(cr, e.name, sx + sample_w + 6.0, cy, 0.0, 0.5);
  }
  cairo_restore(cr);
}

void draw_data(cairo_t* cr, const Panel& p, const PanelLayout& layout) {
  const auto ok = [&](double x, double y) {
    return plottable(x, layout.x_scale) && plottable(y, layout.y_scale);
  };
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const SegmentSet& set : p.segment_sets()) {
    set_color(cr, set.color);
    cairo_set_line_width(cr, set.width);
    for (const Segment& s : set.segments) {
      if (!ok(s.x0, s.y0) || !ok(s.x1, s.y1)) continue;
      cairo_move_to(cr, layout.pixel_x(s.x0), layout.pixel_y(s.y0));
      cairo_line_to(cr, layout.pixel_x(s.x1), layout.pixel_y(s.y1));
    }
    cairo_stroke(cr);
  }
  for (const LineSeries& line : p.lines()) {
    set_color(cr, line.color);
    cairo_set_line_width(cr, line.width);
    set_dash(cr, line.style, line.width);
    bool drawing = false;
    for (std::size_t i = 0; i < line.x.size(); ++i) {
      if (!ok(line.x[i], line.y[i])) {
        drawing = false;
        continue;
      }
      const double px = layout.pixel_x(line.x[i]), py = layout.pixel_y(line.y[i]);
      if (drawing) {
        cairo_line_to(cr, px, py);
      } else {
        cairo_move_to(cr, px, py);
        drawing = true;
      }
    }
    cairo_stroke(cr);
    set_dash(cr, LineStyle::kSolid, 1.0);
    if (line.markers) {
      for (std::size_t i = 0; i < line.x.size(); ++i) {
        if (!ok(line.x[i], line.y[i])) continue;
        cairo_arc(cr, layout.pixel_x(line.x[i]), layout.pixel_y(line.y[i]),
                  std::max(2.5, line.width + 1.0), 0.0, 2.0 * kPi);
        cairo_fill(cr);
      }
    }
  }
  for (const PointSet& points : p.point_sets()) {
    set_color(cr, points.color);
    for (std::size_t i = 0; i < points.x.size(); ++i) {
      if (!ok(points.x[i], points.y[i])) continue;
      cairo_new_sub_path(cr);
      cairo_arc(cr, layout.pixel_x(points.x[i]), layout.pixel_y(points.y[i]), points.radius, 0.0,
                2.0 * kPi);
    }
    cairo_fill(cr);
  }
  for (const TextLabel& t : p.texts()) {
    if (!ok(t.x, t.y)) continue;
    set_font(cr, t.size);
    set_color(cr, t.color);
    const double px = layout.pixel_x(t.x), py = layout.pixel_y(t.y);
    switch (t.anchor) {
      case TextAnchor::kCenter:
        draw_text(cr, t.text, px, py, 0.5, 0.5);
        break;
      case TextAnchor::kLeft:
        draw_text(cr, t.text, px + 4.0, py, 0.0, 0.5);
        break;
      case TextAnchor::kRight:
        draw_text(cr, t.text, px - 4.0, py, 1.0, 0.5);
        break;
      case TextAnchor::kAbove:
        draw_text(cr, t.text, px, py - 4.0, 0.5, 1.0);
        break;
      case TextAnchor::kBelow:
        draw_text(cr, t.text, px, py + 4.0, 0.5, 0.0);
        break;
    }
  }
}

void draw_panel(cairo_t* cr, const Panel& p, const PanelLayout& layout) {
  const double w = layout.right - layout.left, h = layout.bottom - layout.top;
  const std::vector<Tick> xt = ticks_of(p.x, layout.x_lo, layout.x_hi, w);
  const std::vector<Tick> yt = ticks_of(p.y, layout.y_lo, layout.y_hi, h);

  cairo_save(cr);
  cairo_rectangle(cr, layout.left, layout.top, w, h);
  cairo_clip(cr);
  // Spans under everything, their text at the top of the band.
  for (const Span& s : p.spans()) {
    if (!plottable(s.x0, layout.x_scale) || !plottable(s.x1, layout.x_scale)) continue;
    const double x0 = layout.pixel_x(s.x0), x1 = layout.pixel_x(s.x1);
    set_color(cr, s.color);
    cairo_rectangle(cr, std::min(x0, x1), layout.top, std::abs(x1 - x0), h);
    cairo_fill(cr);
    if (!s.text.empty()) {
      cairo_save(cr);
      cairo_rectangle(cr, std::min(x0, x1), layout.top, std::abs(x1 - x0), h);
      cairo_clip(cr);
      set_font(cr, 10.0);
      set_color(cr, {0.2, 0.2, 0.2, 1.0});
      draw_text(cr, s.text, std::min(x0, x1) + 3.0, layout.top + 4.0, 0.0, 0.0);
      cairo_restore(cr);
    }
  }
  // Grid at the major ticks.
  cairo_set_line_width(cr, 1.0);
  set_color(cr, kGrid);
  for (const Tick& t : xt) {
    if (!t.major) continue;
    const double x = std::round(layout.pixel_x(t.value)) + 0.5;
    cairo_move_to(cr, x, layout.top);
    cairo_line_to(cr, x, layout.bottom);
  }
  for (const Tick& t : yt) {
    if (!t.major) continue;
    const double y = std::round(layout.pixel_y(t.value)) + 0.5;
    cairo_move_to(cr, layout.left, y);
    cairo_line_to(cr, layout.right, y);
  }
  cairo_stroke(cr);
  draw_data(cr, p, layout);
  cairo_restore(cr);

  // Frame, tick marks and their labels.
  cairo_set_line_width(cr, 1.0);
  set_color(cr, kFrame);
  cairo_rectangle(cr, std::round(layout.left) + 0.5, std::round(layout.top) + 0.5,
                  std::round(w) - 1.0, std::round(h) - 1.0);
  cairo_stroke(cr);
  set_font(cr, kTickLabelSize);
  for (const Tick& t : xt) {
    const double x = std::round(layout.pixel_x(t.value)) + 0.5;
    cairo_move_to(cr, x, layout.bottom);
    cairo_line_to(cr, x, layout.bottom + (t.major ? 5.0 : 3.0));
    cairo_stroke(cr);
    if (!t.label.empty()) draw_text(cr, t.label, x, layout.bottom + 8.0, 0.5, 0.0);
  }
  for (const Tick& t : yt) {
    const double y = std::round(layout.pixel_y(t.value)) + 0.5;
    cairo_move_to(cr, layout.left, y);
    cairo_line_to(cr, layout.left - (t.major ? 5.0 : 3.0), y);
    cairo_stroke(cr);
    if (!t.label.empty()) draw_text(cr, t.label, layout.left - 8.0, y, 1.0, 0.5);
  }
  // Axis titles: x centred below its tick labels, y rotated left of its tick labels.
  set_font(cr, kAxisTitleSize);
  set_color(cr, kBlack);
  const std::string x_title = p.x.title(), y_title = p.y.title();
  if (!x_title.empty()) {
    draw_text(cr, x_title, 0.5 * (layout.left + layout.right),
              layout.bottom + (p.x.ticks ? 26.0 : 6.0), 0.5, 0.0);
  }
  if (!y_title.empty()) {
    cairo_save(cr);
    cairo_translate(cr, layout.left - (p.y.ticks ? 56.0 : 8.0), 0.5 * (layout.top + layout.bottom));
    cairo_rotate(cr, -0.5 * kPi);
    draw_text(cr, y_title, 0.0, 0.0, 0.5, 1.0);
    cairo_restore(cr);
  }
  if (!p.title.empty()) {
    draw_fitted_text(cr, p.title, 0.5 * (layout.left + layout.right), layout.top - 8.0,
                     layout.right - layout.left + 20.0, kPanelTitleSize, true);
  }
  draw_legend(cr, p, layout);
}

}  // namespace

Result<RgbImage> Figure::render() const {
  T2MX_RETURN_IF_ERROR(check());
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    return Status::error(StatusCode::kInternal, "cairo image surface %dx%d: %s", width_, height_,
                         cairo_status_to_string(cairo_surface_status(surface.get())));
  }
  std::unique_ptr<cairo_t, ContextDeleter> context(cairo_create(surface.get()));
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  if (!title.empty()) {
    set_color(cr, kBlack);
    draw_fitted_text(cr, title, 0.5 * width_, 0.5 * kFigureTitleHeight + 6.0, width_ - 20.0,
                     kFigureTitleSize, true);
  }
  for (std::size_t i = 0; i < panels_.size(); ++i) draw_panel(cr, panels_[i].panel, layout(i));
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    return Status::error(StatusCode::kInternal, "cairo drawing: %s",
                         cairo_status_to_string(cairo_status(cr)));
  }
  cairo_surface_flush(surface.get());
  RgbImage image;
  image.width = width_;
  image.height = height_;
  image.pixels.resize(static_cast<std::size_t>(width_) * height_ * 3);
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < height_; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < width_; ++x) {
      std::uint8_t* out = &image.pixels[(static_cast<std::size_t>(y) * width_ + x) * 3];
      out[0] = static_cast<std::uint8_t>(row[x] >> 16);
      out[1] = static_cast<std::uint8_t>(row[x] >> 8);
      out[2] = static_cast<std::uint8_t>(row[x]);
    }
  }
  return image;
}

Result<std::string> Figure::to_png() const {
  T2MX_ASSIGN_OR_RETURN(const RgbImage image, render());
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    return Status::error(StatusCode::kInternal, "cairo image surface: %s",
                         cairo_status_to_string(cairo_surface_status(surface.get())));
  }
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) row[x] = 0xff000000u | image.at(x, y);
  }
  cairo_surface_mark_dirty(surface.get());
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(
      surface.get(),
      [](void* closure, const unsigned char* bytes, unsigned int length) {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(bytes), length);
        return CAIRO_STATUS_SUCCESS;
      },
      &png);
  if (status != CAIRO_STATUS_SUCCESS) {
    return Status::error(StatusCode::kInternal, "cairo PNG encoder: %s",
                         cairo_status_to_string(status));
  }
  return png;
}

}  // namespace t2mx::plot
