// Reference causal attention for ONE new position against a KV cache (token generation).
//
// KV cache layout (fp32, chosen for accuracy: the caches of T2M-X's GPT at 129 positions
// are a few MB): k_cache and v_cache are each [heads][max_len][head_dim]; position p of
// head h is at ((h * max_len) + p) * head_dim. The caller writes the new position's k and
// v at index length - 1 BEFORE calling. For each head h:
//   s_p = (q_h . k_{h,p}) / sqrt(head_dim), p in [0, length)   (causal: nothing later exists)
//   out_h = sum_p softmax(s)_p v_{h,p}
// q and out are [heads][head_dim] (the usual [E] vector, E = heads * head_dim).
#pragma once

namespace t2mx::kernels {

struct AttentionStepShape {
  int heads = 0;
  int head_dim = 0;
  int max_len = 0;  // positions the cache holds
  int length = 0;   // valid positions, including the new one; in [1, max_len]
};

}  // namespace t2mx::kernels

namespace t2mx::kernels::reference {

// scores: caller scratch of at least `length` floats. No allocation.
void attention_step(const AttentionStepShape& shape, const float* q, const float* k_cache,
                    const float* v_cache, float* scores, float* out);

}  // namespace t2mx::kernels::reference
