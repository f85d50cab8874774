// The random numbers of the synthetic benchmark: SplitMix64, written out here rather than taken
// from <random> so that a (seed, index) pair gives the same sequence with every standard library
// and on every architecture, and so each sequence's generator is derived from (seed, index)
// alone (the output does not depend on how many threads made it or in which order).
//
// Every draw is its own statement (or the only draw of its expression): C++ leaves the order of a
// call's arguments and of +'s operands unspecified, so two draws in one expression give the
// compilers a choice, and GCC and Clang chose differently (tests/synth/golden_hash_test.cc pins
// the bytes, and the host-clang-synth preset runs it with Clang).
#pragma once

#include <cstdint>

namespace t2mx::synth {

// SplitMix64's finaliser: a bijective 64-bit mix.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The seed of sequence `index` of a run started with `seed`.
inline std::uint64_t sequence_seed(std::uint64_t seed, std::uint64_t index) {
  return mix64(mix64(seed) ^ mix64(index ^ 0xD1B54A32D192ED03ull));
}

// A small value-type generator (SplitMix64 stream). Copying it forks the stream.
class SynthRandom {
 public:
  explicit SynthRandom(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 24 bits.
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
  // Uniform in [lo, hi).
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n >= 1.
  int below(int n) { return static_cast<int>((next() >> 33) % static_cast<std::uint64_t>(n)); }
  bool chance(float p) { return uniform() < p; }
  // Approximately standard normal (sum of four uniforms, rescaled): cheap and bounded (|x| < 3.5),
  // which is what jitter wants.
  float normal() {
    // One draw per statement: the operands of + are unsequenced, so a sum of four calls could
    // take the draws in any order (and round differently).
    float s = uniform();
    s += uniform();
    s += uniform();
    s += uniform();
    return (s - 2.0f) * 1.7320508f;
  }
  // A new independent stream (for a sub-task whose draws must not shift the others).
  SynthRandom fork() { return SynthRandom(mix64(next())); }

 private:
  std::uint64_t state_;
};

}  // namespace t2mx::synth
