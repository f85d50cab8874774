// The easing curves every synthetic part shares: smoothstep (no overshoot, zero slope at both
// ends, so blended poses stay inside their limits) and the on/off envelope built from it. One
// definition so body, hands and face ramp identically.
#pragma once

#include <algorithm>

namespace t2mx::synth {

// 3x^2 - 2x^3 on x clamped to [0, 1].
inline float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// 0 -> 1 over `ramp` seconds at the start of a `duration`-second action, 1 -> 0 over its last
// `ramp` seconds (the ramp shrinks to half the duration for short actions).
inline float envelope(float t, float duration, float ramp) {
  ramp = std::min(ramp, 0.5f * duration);
  return smoothstep(t / ramp) * smoothstep((duration - t) / ramp);
}

}  // namespace t2mx::synth
