// The training batch sampler: draws fixed-size batches of sample indices from a pool (e.g. the
// train split filtered to what a stage trains on), shuffled once per epoch, and guarantees that
// every modality present in the pool appears in at least one sample of every batch (the issue's
// "at least one sample of every modality in each batch", needed by the GPT's masked hand/face
// branches and the consistency loss).
//
// Determinism: the epoch-e order is a Fisher-Yates shuffle driven by a std::mt19937_64 seeded
// from (seed, e); the samples swapped in to satisfy the guarantee come from a generator seeded
// from (seed, batch number). So the whole stream is a function of (seed, pool) and the position
// in it, and the sampler's state is three integers (SamplerState), saved in checkpoints as text.
// Torch-free. Copyable; owns its pool.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "runtime/core/result.h"

namespace t2mx::train {

// Bit i set: the sample carries modality i (0 body, 1 hand, 2 face; up to 8 kinds).
using ModalityBits = std::uint8_t;
inline constexpr ModalityBits kBodyBit = 1u << 0;
inline constexpr ModalityBits kHandBit = 1u << 1;
inline constexpr ModalityBits kFaceBit = 1u << 2;

// Where the sampler is in its stream.
struct SamplerState {
  std::uint64_t epoch = 0;          // current epoch
  std::uint64_t position = 0;       // next index into the epoch's order
  std::uint64_t batches_drawn = 0;  // batches returned so far
  bool operator==(const SamplerState& o) const {
    return epoch == o.epoch && position == o.position && batches_drawn == o.batches_drawn;
  }
};

// Uniform in [0, n), n > 0, by rejection: the same numbers with every standard library
// (std::uniform_int_distribution's algorithm is the library's choice).
std::size_t uniform_below(std::mt19937_64& rng, std::size_t n);

std::string sampler_state_to_text(const SamplerState& state);  // "epoch position batches"
Result<SamplerState> sampler_state_from_text(const std::string& text);

class BatchSampler {
 public:
  // `pool[i]` is a sample index handed back in batches; `modalities[i]` what it carries.
  // Errors (kInvalidArgument, naming the argument): empty pool, sizes that differ, a batch
  // smaller than the number of distinct modalities in the pool (the guarantee cannot hold).
  static Result<BatchSampler> create(std::vector<std::size_t> pool,
                                     std::vector<ModalityBits> modalities, int batch_size,
                                     std::uint64_t seed);

  // The next batch_size sample indices (the pool wraps into the next epoch, reshuffled).
  std::vector<std::size_t> next_batch();

  // Union of the modalities in the pool: what every batch covers.
  ModalityBits pool_modalities() const { return pool_modalities_; }
  int batch_size() const { return batch_size_; }
  std::size_t pool_size() const { return pool_.size(); }
  const SamplerState& state() const { return state_; }
  // Continues from `state` (as saved by state()); position must be inside the pool.
  Status restore(const SamplerState& state);

 private:
  BatchSampler() = default;
  void shuffle_epoch();

  std::vector<std::size_t> pool_;
  std::vector<ModalityBits> modalities_;
  std::vector<std::size_t> order_;                  // positions into pool_ for this epoch
  std::vector<std::vector<std::size_t>> carriers_;  // per modality bit: positions carrying it
  ModalityBits pool_modalities_ = 0;
  int batch_size_ = 0;
  std::uint64_t seed_ = 0;
  SamplerState state_;
};

// Every stage keeps its sampler in the checkpoint note "sampler" (sampler_state_to_text).
void save_sampler_note(const BatchSampler& sampler, std::map<std::string, std::string>* notes);
// Errors: kInvalidFile when the note is missing or malformed; BatchSampler::restore's.
Status restore_sampler_note(const std::map<std::string, std::string>& notes, BatchSampler* sampler);

}  // namespace t2mx::train
