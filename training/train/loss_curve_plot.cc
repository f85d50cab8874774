// Loss curves of a run as a figure of the plotting library (see loss_curve_plot.h).
#include "training/train/loss_curve_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace t2mx::train {

bool wants_log_scale(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  bool any = false;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (v <= 0.0) return false;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    any = true;
  }
  return any && hi >= 20.0 * lo;
}

std::vector<double> running_mean(const std::vector<double>& values) {
  const int n = static_cast<int>(values.size());
  const int window = std::max(1, static_cast<int>(std::lround(n / 60.0)));
  const int half = window / 2;
  std::vector<double> out(values.size());
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    int count = 0;
    for (int k = std::max(0, i - half); k <= std::min(n - 1, i - half + window - 1); ++k) {
      if (!std::isfinite(values[k])) continue;
      sum += values[k];
      ++count;
    }
    out[i] = count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

plot::Figure loss_curve_figure(const std::string& title, const std::vector<LossSeries>& series,
                               int width, int panel_height) {
  std::vector<std::string> units;
  for (const LossSeries& s : series) {
    if (std::find(units.begin(), units.end(), s.unit) == units.end()) units.push_back(s.unit);
  }
  if (units.empty()) units.push_back("");
  const int rows = static_cast<int>(units.size());
  plot::Figure figure(width, rows * panel_height + (title.empty() ? 0 : 30), rows, 1);
  figure.title = title;
  for (int r = 0; r < rows; ++r) {
    plot::Panel& panel = figure.add_panel(r, 0);
    panel.x.label = "optimizer step";
    panel.x.min = 0.0;
    panel.y.label = units[r] == "codes" ? "perplexity" : "loss";
    panel.y.unit = units[r];
    // A term that is 0 throughout (e.g. the velocity term of an expert with alpha = 0) says
    // nothing about the scale: it does not keep the others off a log axis, and on one it is
    // listed as such rather than drawn.
    const auto all_zero = [](const LossSeries& s) {
      bool any = false;
      for (double v : s.values) {
        if (!std::isfinite(v)) continue;
        if (v != 0.0) return false;
        any = true;
      }
      return any;
    };
    std::vector<double> values;
    for (const LossSeries& s : series) {
      if (s.unit == units[r] && !all_zero(s)) {
        values.insert(values.end(), s.values.begin(), s.values.end());
      }
    }
    const bool log_scale = wants_log_scale(values);
    if (log_scale) panel.y.scale = plot::AxisScale::kLog10;
    int colour = 0;
    for (const LossSeries& s : series) {
      if (s.unit != units[r]) continue;
      const plot::Color c = plot::palette_color(colour++);
      if (log_scale && all_zero(s)) {
        plot::LineSeries listed;
        listed.name = s.name + " (0 throughout)";
        listed.color = c;
        panel.add(listed);
        continue;
      }
      if (s.validation) {
        plot::LineSeries line;
        line.name = s.name;
        line.x = s.steps;
        line.y = s.values;
        line.color = c;
        line.width = 2.0;
        line.style = plot::LineStyle::kDashed;
        line.markers = true;
        panel.add(line);
        continue;
      }
      plot::LineSeries raw;
      raw.x = s.steps;
      raw.y = s.values;
      raw.color = plot::with_alpha(c, 0.22);
      raw.width = 1.0;
      panel.add(raw);
      plot::LineSeries mean;
      mean.name = s.name;
      mean.x = s.steps;
      mean.y = running_mean(s.values);
      mean.color = c;
      mean.width = 2.0;
      panel.add(mean);
    }
    double last_step = 0.0;
    for (const LossSeries& s : series) {
      for (double step : s.steps) last_step = std::max(last_step, step);
    }
    panel.x.max = std::max(1.0, last_step);
    panel.title = units[r] == "codes" ? "codebook perplexity (codes in use)"
                                      : "losses (light: every step; solid: running mean)";
  }
  return figure;
}

Status write_loss_curve_png(const std::string& path, const std::string& title,
                            const std::vector<LossSeries>& series) {
  return loss_curve_figure(title, series).write_png(path);
}

}  // namespace t2mx::train
