// Tests of the seeded every-modality batch sampler (training/train/batch_sampler.h).
#include "training/train/batch_sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace t2mx::train {
namespace {

// 100 body samples, 7 of them with hands, 1 face-only sample: the rare modalities would miss
// most batches of 8 without the guarantee.
struct Pool {
  std::vector<std::size_t> indices;
  std::vector<ModalityBits> modalities;
};

Pool skewed_pool() {
  Pool pool;
  for (std::size_t i = 0; i < 101; ++i) {
    pool.indices.push_back(1000 + i);
    if (i == 100) {
      pool.modalities.push_back(kFaceBit);
    } else {
      pool.modalities.push_back(i % 14 == 3 ? (kBodyBit | kHandBit) : kBodyBit);
    }
  }
  return pool;
}

ModalityBits batch_modalities(const Pool& pool, const std::vector<std::size_t>& batch) {
  ModalityBits bits = 0;
  for (std::size_t index : batch) bits |= pool.modalities[index - 1000];
  return bits;
}

TEST(BatchSampler, EveryBatchHoldsEveryModalityOfThePool) {
  const Pool pool = skewed_pool();
  Result<BatchSampler> sampler = BatchSampler::create(pool.indices, pool.modalities, 8, 7);
  ASSERT_TRUE(sampler.ok()) << sampler.status().message();
  EXPECT_EQ(sampler->pool_modalities(), kBodyBit | kHandBit | kFaceBit);
  for (int b = 0; b < 500; ++b) {
    const std::vector<std::size_t> batch = sampler->next_batch();
    ASSERT_EQ(batch.size(), 8u);
    for (std::size_t index : batch) {
      ASSERT_GE(index, 1000u);
      ASSERT_LT(index, 1101u);
    }
    ASSERT_EQ(batch_modalities(pool, batch), kBodyBit | kHandBit | kFaceBit) << "batch " << b;
  }
}

TEST(BatchSampler, GuaranteeHoldsWithBatchEqualToModalityCount) {
  const Pool pool = skewed_pool();
  Result<BatchSampler> sampler = BatchSampler::create(pool.indices, pool.modalities, 3, 11);
  ASSERT_TRUE(sampler.ok());
  for (int b = 0; b < 300; ++b) {
    ASSERT_EQ(batch_modalities(pool, sampler->next_batch()), kBodyBit | kHandBit | kFaceBit);
  }
}

TEST(BatchSampler, OneEpochVisitsEverySampleOnceWhenNoSwapIsNeeded) {
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < 40; ++i) indices.push_back(i * 3);
  const std::vector<ModalityBits> bits(40, kBodyBit);
  Result<BatchSampler> sampler = BatchSampler::create(indices, bits, 8, 5);
  ASSERT_TRUE(sampler.ok());
  std::multiset<std::size_t> seen;
  for (int b = 0; b < 5; ++b) {
    for (std::size_t index : sampler->next_batch()) seen.insert(index);
  }
  EXPECT_EQ(seen, std::multiset<std::size_t>(indices.begin(), indices.end()));
  EXPECT_EQ(sampler->state().epoch, 0u);
  EXPECT_EQ(sampler->state().position, 40u);
  // The next batch starts epoch 1 in a different order.
  const std::vector<std::size_t> next = sampler->next_batch();
  EXPECT_EQ(sampler->state().epoch, 1u);
  EXPECT_EQ(next.size(), 8u);
}

TEST(BatchSampler, SameSeedSameStreamOtherSeedOtherStream) {
  const Pool pool = skewed_pool();
  Result<BatchSampler> a = BatchSampler::create(pool.indices, pool.modalities, 8, 42);
  Result<BatchSampler> b = BatchSampler::create(pool.indices, pool.modalities, 8, 42);
  Result<BatchSampler> c = BatchSampler::create(pool.indices, pool.modalities, 8, 43);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  bool any_difference = false;
  for (int i = 0; i < 40; ++i) {
    const auto batch_a = a->next_batch();
    EXPECT_EQ(batch_a, b->next_batch());
    if (batch_a != c->next_batch()) any_difference = true;
  }
  EXPECT_TRUE(any_difference);
}

TEST(BatchSampler, RestoredStateContinuesTheSameStream) {
  const Pool pool = skewed_pool();
  Result<BatchSampler> original = BatchSampler::create(pool.indices, pool.modalities, 8, 9);
  ASSERT_TRUE(original.ok());
  for (int i = 0; i < 17; ++i) original->next_batch();  // crosses an epoch boundary (101 / 8)
  const std::string saved = sampler_state_to_text(original->state());

  Result<BatchSampler> resumed = BatchSampler::create(pool.indices, pool.modalities, 8, 9);
  ASSERT_TRUE(resumed.ok());
  Result<SamplerState> state = sampler_state_from_text(saved);
  ASSERT_TRUE(state.ok()) << state.status().message();
  EXPECT_EQ(*state, original->state());
  ASSERT_TRUE(resumed->restore(*state).is_ok());
  for (int i = 0; i < 30; ++i) ASSERT_EQ(original->next_batch(), resumed->next_batch()) << i;
}

TEST(BatchSampler, ImpossibleGuaranteeAndBadInputsAreRejectedByName) {
  const Pool pool = skewed_pool();
  Result<BatchSampler> small = BatchSampler::create(pool.indices, pool.modalities, 2, 1);
  ASSERT_FALSE(small.ok());
  EXPECT_NE(std::string(small.status().message()).find("batch_size"), std::string::npos);
  Result<BatchSampler> empty = BatchSampler::create({}, {}, 4, 1);
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(std::string(empty.status().message()).find("pool"), std::string::npos);
  Result<BatchSampler> mismatch = BatchSampler::create({1, 2}, {kBodyBit}, 4, 1);
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(std::string(mismatch.status().message()).find("modalities"), std::string::npos);
  EXPECT_FALSE(sampler_state_from_text("1 2").ok());
  EXPECT_FALSE(sampler_state_from_text("1 2 3 junk").ok());
  Result<BatchSampler> sampler = BatchSampler::create(pool.indices, pool.modalities, 8, 1);
  ASSERT_TRUE(sampler.ok());
  SamplerState past;
  past.position = 500;
  EXPECT_FALSE(sampler->restore(past).is_ok());
}

}  // namespace
}  // namespace t2mx::train
