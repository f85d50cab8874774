// Internal to tools/plot: the sizes the layout (figure.cc) and the drawing (figure_render.cc)
// share, so a panel's plot area is computed once, the same way for both.
#pragma once

#include "tools/plot/figure.h"

namespace t2mx::plot {

inline constexpr double kFigureTitleHeight = 30.0;
inline constexpr double kFigureTitleSize = 16.0;
inline constexpr double kPanelTitleSize = 13.0;
inline constexpr double kAxisTitleSize = 12.0;
inline constexpr double kTickLabelSize = 11.0;
inline constexpr double kLegendTextSize = 11.0;
inline constexpr const char* kFontFamily = "DejaVu Sans";

struct CellBox {
  double left, top, right, bottom;
};

// The pixels of cells [row, row + rows) x [column, column + columns) of a width x height
// figure divided into grid_rows x grid_columns (below the title band when there is a title).
inline CellBox cell_box(int width, int height, int grid_rows, int grid_columns, bool has_title,
                        int row, int column, int rows, int columns) {
  const double top0 = has_title ? kFigureTitleHeight : 0.0;
  const double cell_w = static_cast<double>(width) / grid_columns;
  const double cell_h = (height - top0) / grid_rows;
  return {column * cell_w, top0 + row * cell_h, (column + columns) * cell_w,
          top0 + (row + rows) * cell_h};
}

struct Margins {
  double left, top, right, bottom;
};

// Room around a panel's plot area: tick labels and the rotated y title on the left, tick labels
// and the x title below, the panel title above.
inline Margins panel_margins(const Panel& p) {
  Margins m{10.0, 8.0, 12.0, 8.0};
  if (!p.title.empty()) m.top += 20.0;
  if (p.y.ticks) m.left += 48.0;
  if (!p.y.title().empty()) m.left += 18.0;
  if (p.x.ticks) m.bottom += 18.0;
  if (!p.x.title().empty()) m.bottom += 18.0;
  if (p.legend == LegendPlace::kOutsideRight) m.right += kLegendColumnWidth;
  return m;
}

// About how many tick intervals an axis of `pixels` length holds (labels stay readable).
inline int tick_target(double pixels) {
  const int target = static_cast<int>(pixels / 70.0);
  return target < 2 ? 2 : (target > 10 ? 10 : target);
}

}  // namespace t2mx::plot
