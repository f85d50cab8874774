// Seeded batch sampler with the every-modality guarantee (see batch_sampler.h).
#include "training/train/batch_sampler.h"

#include <array>
#include <cinttypes>
#include <cstdio>
#include <random>

namespace t2mx::train {
namespace {

constexpr int kModalityKinds = 8;

// A generator for stream `stream` (0: epoch order, 1: fill-ins) at `counter`.
std::mt19937_64 seeded_generator(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(counter),
                         static_cast<std::uint32_t>(counter >> 32)};
  return std::mt19937_64(sequence);
}

}  // namespace

std::size_t uniform_below(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit = UINT64_MAX - (UINT64_MAX % range);
  std::uint64_t draw = rng();
  while (draw >= limit) draw = rng();
  return static_cast<std::size_t>(draw % range);
}

std::string sampler_state_to_text(const SamplerState& state) {
  char text[96];
  std::snprintf(text, sizeof(text), "%" PRIu64 " %" PRIu64 " %" PRIu64, state.epoch, state.position,
                state.batches_drawn);
  return text;
}

Result<SamplerState> sampler_state_from_text(const std::string& text) {
  SamplerState state;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%" SCNu64 " %" SCNu64 " %" SCNu64 " %c", &state.epoch,
                  &state.position, &state.batches_drawn, &tail) != 3) {
    return Status::error(StatusCode::kInvalidFile, "sampler state '%.60s' is not three integers",
                         text.c_str());
  }
  return state;
}

Result<BatchSampler> BatchSampler::create(std::vector<std::size_t> pool,
                                          std::vector<ModalityBits> modalities, int batch_size,
                                          std::uint64_t seed) {
  if (pool.empty()) return Status::error(StatusCode::kInvalidArgument, "pool is empty");
  if (modalities.size() != pool.size()) {
    return Status::error(StatusCode::kInvalidArgument, "modalities has %zu entries, pool has %zu",
                         modalities.size(), pool.size());
  }
  if (batch_size <= 0) {
    return Status::error(StatusCode::kInvalidArgument, "batch_size %d", batch_size);
  }
  BatchSampler sampler;
  sampler.carriers_.resize(kModalityKinds);
  for (std::size_t i = 0; i < modalities.size(); ++i) {
    sampler.pool_modalities_ |= modalities[i];
    for (int bit = 0; bit < kModalityKinds; ++bit) {
      if (modalities[i] & (1u << bit)) sampler.carriers_[bit].push_back(i);
    }
  }
  int kinds = 0;
  for (int bit = 0; bit < kModalityKinds; ++bit) kinds += (sampler.pool_modalities_ >> bit) & 1;
  if (batch_size < kinds) {
    return Status::error(StatusCode::kInvalidArgument,
                         "batch_size %d is smaller than the %d modalities of the pool", batch_size,
                         kinds);
  }
  sampler.pool_ = std::move(pool);
  sampler.modalities_ = std::move(modalities);
  sampler.batch_size_ = batch_size;
  sampler.seed_ = seed;
  sampler.shuffle_epoch();
  return sampler;
}

void BatchSampler::shuffle_epoch() {
  order_.resize(pool_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  std::mt19937_64 rng = seeded_generator(seed_, 0, state_.epoch);
  for (std::size_t i = order_.size(); i > 1; --i) {
    std::swap(order_[i - 1], order_[uniform_below(rng, i)]);
  }
}

std::vector<std::size_t> BatchSampler::next_batch() {
  std::vector<std::size_t> positions;
  positions.reserve(static_cast<std::size_t>(batch_size_));
  while (positions.size() < static_cast<std::size_t>(batch_size_)) {
    if (state_.position == order_.size()) {
      ++state_.epoch;
      state_.position = 0;
      shuffle_epoch();
    }
    positions.push_back(order_[state_.position++]);
  }
  // Guarantee: for each modality of the pool missing from the batch, swap in a random carrier,
  // replacing a slot that is not the only carrier of a modality already covered.
  std::mt19937_64 rng = seeded_generator(seed_, 1, state_.batches_drawn);
  std::array<int, kModalityKinds> count{};
  for (std::size_t p : positions) {
    for (int bit = 0; bit < kModalityKinds; ++bit) count[bit] += (modalities_[p] >> bit) & 1;
  }
  for (int bit = 0; bit < kModalityKinds; ++bit) {
    if (!((pool_modalities_ >> bit) & 1) || count[bit] > 0) continue;
    const std::vector<std::size_t>& carriers = carriers_[bit];
    const std::size_t incoming = carriers[uniform_below(rng, carriers.size())];
    for (std::size_t slot = positions.size(); slot-- > 0;) {
      const ModalityBits outgoing = modalities_[positions[slot]];
      bool sole_carrier = false;
      for (int other = 0; other < kModalityKinds; ++other) {
        if (((outgoing >> other) & 1) && count[other] == 1) sole_carrier = true;
      }
      if (sole_carrier) continue;
      for (int other = 0; other < kModalityKinds; ++other) {
        count[other] -= (outgoing >> other) & 1;
        count[other] += (modalities_[incoming] >> other) & 1;
      }
      positions[slot] = incoming;
      break;
    }
  }
  ++state_.batches_drawn;
  std::vector<std::size_t> batch(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) batch[i] = pool_[positions[i]];
  return batch;
}

Status BatchSampler::restore(const SamplerState& state) {
  if (state.position > pool_.size()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "sampler position %llu is past the pool of %zu",
                         static_cast<unsigned long long>(state.position), pool_.size());
  }
  state_ = state;
  shuffle_epoch();
  return Status::success();
}

void save_sampler_note(const BatchSampler& sampler, std::map<std::string, std::string>* notes) {
  (*notes)["sampler"] = sampler_state_to_text(sampler.state());
}

Status restore_sampler_note(const std::map<std::string, std::string>& notes,
                            BatchSampler* sampler) {
  const auto it = notes.find("sampler");
  if (it == notes.end()) {
    return Status::error(StatusCode::kInvalidFile, "checkpoint note 'sampler' is missing");
  }
  T2MX_ASSIGN_OR_RETURN(const SamplerState state, sampler_state_from_text(it->second));
  return sampler->restore(state);
}

}  // namespace t2mx::train
