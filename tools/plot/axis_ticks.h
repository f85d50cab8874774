// Where an axis puts its ticks and what their labels say, for linear and log-10 axes. Pure
// arithmetic (no drawing), so the choices are tested directly: linear ticks are "nice" steps
// (1, 2 or 5 times a power of ten) covering the range; log ticks are the decades, with the
// 2..9 multiples as unlabelled minor ticks, and labelled 2 and 5 multiples (then 3) when the
// range holds too few decades to read values off.
#pragma once

#include <string>
#include <vector>

namespace t2mx::plot {

struct Tick {
  double value = 0.0;
  std::string label;  // empty for a minor tick
  bool major = true;
};

// The data range an axis spans, lo < hi.
struct AxisRange {
  double lo = 0.0;
  double hi = 1.0;
};

// A nice step for about `target` intervals over [lo, hi] (hi > lo): 1, 2 or 5 x 10^k.
double nice_step(double lo, double hi, int target);

// Linear ticks over [lo, hi] (inclusive), at most about `target` + 1 of them, labelled with as
// many decimals as the step needs ("0", "500", "1000"; "0.0", "0.5", "1.0"); a value within
// 1e-12 steps of zero prints as zero, never "-0".
std::vector<Tick> linear_ticks(double lo, double hi, int target);

// Log-10 ticks over [lo, hi] (0 < lo < hi): majors at every decade inside, labelled
// ("0.01", "0.1", "1", "10"; 1e-4 and below, 1e5 and above as "1e-4", "1e5"); minors at the 2..9
// multiples; when fewer than three labelled ticks fall inside, the 2 and 5 multiples (then 3)
// are labelled too.
std::vector<Tick> log_ticks(double lo, double hi);

// The range a linear axis shows for data in [lo, hi]: extended to the enclosing nice steps of
// `target` intervals; a degenerate range becomes [v - 1, v + 1] (v = 0) or v -+ 10 %.
AxisRange padded_linear_range(double lo, double hi, int target);

// The range a log axis shows for data in [lo, hi] (both > 0): out to the enclosing 1/2/5
// multiples of their decades (so 0.03 .. 7 shows 0.02 .. 10).
AxisRange padded_log_range(double lo, double hi);

// Formats `value` for a tick label given the step between ticks (how many decimals it needs).
std::string format_tick(double value, double step);

}  // namespace t2mx::plot
