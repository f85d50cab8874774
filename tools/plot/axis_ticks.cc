// Tick positions and labels of linear and log-10 axes (see axis_ticks.h).
#include "tools/plot/axis_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace t2mx::plot {
namespace {

// Decimals a label needs for ticks `step` apart (0 for steps >= 1).
int decimals_for(double step) {
  if (step >= 1.0) return 0;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 12);
}

std::string decade_label(int exponent) {
  if (exponent <= -4 || exponent >= 5) return "1e" + std::to_string(exponent);
  return format_tick(std::pow(10.0, exponent), std::pow(10.0, std::min(exponent, 0)));
}

}  // namespace

double nice_step(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(target, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  const double nice = fraction <= 1.0 ? 1.0 : fraction <= 2.0 ? 2.0 : fraction <= 5.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

std::string format_tick(double value, double step) {
  if (std::abs(value) < 1e-12 * std::max(std::abs(step), 1e-300)) value = 0.0;
  const double magnitude = std::abs(value);
  char text[48];
  if (magnitude != 0.0 && (magnitude >= 1e6 || magnitude < 1e-4)) {
    std::snprintf(text, sizeof(text), "%.3g", value);
  } else {
    std::snprintf(text, sizeof(text), "%.*f", decimals_for(step), value);
  }
  std::string label = text;
  // "-0", "-0.00": a rounding leftover, not a negative tick.
  if (label[0] == '-' && label.find_first_not_of("0.", 1) == std::string::npos) label.erase(0, 1);
  return label;
}

std::vector<Tick> linear_ticks(double lo, double hi, int target) {
  std::vector<Tick> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double step = nice_step(lo, hi, target);
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first;; k += 1.0) {
    const double value = k * step;
    if (value > hi + step * 1e-9) break;
    ticks.push_back({value, format_tick(value, step), true});
    if (ticks.size() > 1000) break;  // cannot happen with a finite step; a guard all the same
  }
  return ticks;
}

std::vector<Tick> log_ticks(double lo, double hi) {
  std::vector<Tick> ticks;
  if (!(hi > lo) || !(lo > 0.0) || !std::isfinite(hi)) return ticks;
  const int first = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  const int last = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  const auto inside = [&](double v) { return v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9); };
  int labelled = 0;
  for (int e = first; e <= last; ++e) {
    const double decade = std::pow(10.0, e);
    if (inside(decade)) ++labelled;
  }
  // Few decades inside: label the 2 and 5 multiples, then the 3 ones, so values can be read.
  std::vector<int> labelled_multiples;
  if (labelled < 3) labelled_multiples = {2, 5};
  int with_multiples = labelled;
  for (int e = first; e <= last; ++e) {
    for (int m : {2, 5}) with_multiples += inside(m * std::pow(10.0, e)) ? 1 : 0;
  }
  if (labelled < 3 && with_multiples < 3) labelled_multiples = {2, 3, 5};
  for (int e = first; e <= last; ++e) {
    const double decade = std::pow(10.0, e);
    for (int m = 1; m <= 9; ++m) {
      const double value = m * decade;
      if (!inside(value)) continue;
      const bool label = m == 1 || std::find(labelled_multiples.begin(), labelled_multiples.end(),
                                             m) != labelled_multiples.end();
      Tick tick;
      tick.value = value;
      tick.major = m == 1 || label;
      if (m == 1) {
        tick.label = decade_label(e);
      } else if (label) {
        tick.label = format_tick(value, decade);
      }
      ticks.push_back(tick);
    }
  }
  return ticks;
}

AxisRange padded_linear_range(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    return {lo - pad, hi + pad};
  }
  const double step = nice_step(lo, hi, target);
  return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step};
}

AxisRange padded_log_range(double lo, double hi) {
  if (!(lo > 0.0) || !(hi > 0.0) || !std::isfinite(lo) || !std::isfinite(hi)) return {1.0, 10.0};
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) return {lo / 2.0, hi * 2.0};
  const auto down = [](double v) {
    const double decade = std::pow(10.0, std::floor(std::log10(v) + 1e-9));
    for (double m : {5.0, 2.0, 1.0}) {
      if (m * decade <= v * (1 + 1e-9)) return m * decade;
    }
    return decade;
  };
  const auto up = [](double v) {
    const double decade = std::pow(10.0, std::floor(std::log10(v) + 1e-9));
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
      if (m * decade >= v * (1 - 1e-9)) return m * decade;
    }
    return 10.0 * decade;
  };
  return {down(lo), up(hi)};
}

}  // namespace t2mx::plot
