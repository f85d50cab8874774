// Forward + backward + AdamW step time of one batch for the `small` and `paper` configurations:
// each VQ-VAE expert on a window of optim.window_frames frames, and the text encoder + GPT +
// consistency on block_size - 1 tokens. Batch = the config's optim.batch_size unless
// T2MX_STEP_BATCH is set (the paper GPT at 256 takes minutes on 2 cores). Threads: 2, or
// T2MX_STEP_THREADS, set up as t2mx-train does (training/train/cpu_threads.h). Inputs are random:
// time does not depend on values.
//
//   build/<dir>/tests/models/models_step_benchmark --benchmark_filter=small
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include <torch/torch.h>

#include "training/models/consistency.h"
#include "training/models/text_encoder.h"
#include "training/models/vq_vae.h"
#include "training/train/cpu_threads.h"

namespace t2mx::models {
namespace {

int env_int(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value != nullptr ? std::atoi(value) : fallback;
}

int batch_of(const ModelConfig& config) {
  return env_int("T2MX_STEP_BATCH", config.optim.batch_size);
}

void vq_step(benchmark::State& state, ModelConfig config, Modality modality) {
  torch::manual_seed(0);
  const VqConfig& vc = config.vq(modality);
  VqVae vq(vc);
  vq->train();
  torch::optim::AdamW optimizer(vq->parameters(),
                                torch::optim::AdamWOptions(config.optim.vq.learning_rate)
                                    .betas({config.optim.vq.beta1, config.optim.vq.beta2}));
  const int batch = batch_of(config);
  const torch::Tensor motion = torch::randn({batch, config.optim.window_frames, vc.input_dim});
  for (auto _ : state) {
    const VqLoss loss = vq_loss(vc, motion, vq(motion));
    optimizer.zero_grad();
    loss.total.backward();
    optimizer.step();
    benchmark::DoNotOptimize(loss.total.item<float>());
  }
  state.counters["batch"] = batch;
}

void gpt_step(benchmark::State& state, ModelConfig config) {
  torch::manual_seed(0);
  const GptConfig& g = config.gpt;
  ClipTextEncoder text(config.text);
  MultiIndexGpt gpt(g);
  ConsistencyExtractors extractors(g.codebook_size, config.consistency);
  gpt->train();
  std::vector<torch::Tensor> parameters = gpt->parameters();
  for (const auto& p : extractors->parameters()) parameters.push_back(p);
  if (config.text.trainable) {
    for (const auto& p : text->parameters()) parameters.push_back(p);
  }
  torch::optim::AdamW optimizer(parameters,
                                torch::optim::AdamWOptions(config.optim.gpt.learning_rate)
                                    .betas({config.optim.gpt.beta1, config.optim.gpt.beta2}));
  const int batch = batch_of(config);
  const int tokens = g.block_size - 1;
  const torch::Tensor ids = torch::randint(1, config.text.vocab_size - 1,
                                           {batch, config.text.context_length}, torch::kLong);
  const torch::Tensor eot = torch::randint(2, 20, {batch}, torch::kLong);  // caption-like lengths
  GptTargets targets;
  targets.body = torch::randint(g.codebook_size, {batch, tokens + 1}, torch::kLong);
  targets.hand = torch::randint(g.codebook_size, {batch, tokens + 1}, torch::kLong);
  targets.face = torch::randint(g.codebook_size, {batch, tokens + 1}, torch::kLong);
  targets.hand_mask = torch::rand({batch}) < 0.7;
  targets.face_mask = torch::rand({batch}) < 0.7;
  for (auto _ : state) {
    const torch::Tensor input =
        corrupt_input_tokens(targets.body.slice(1, 0, tokens), g.pkeep, g.codebook_size);
    const GptLogits logits = gpt(text(ids, eot), input);
    const FinalLoss loss = final_loss(g, config.consistency, &extractors, logits, targets);
    optimizer.zero_grad();
    loss.total.backward();
    optimizer.step();
    benchmark::DoNotOptimize(loss.total.item<float>());
  }
  state.counters["batch"] = batch;
  state.counters["tokens"] = tokens;
}

void register_gpt(const std::string& name, const ModelConfig& config, int iterations) {
  benchmark::RegisterBenchmark(name.c_str(), gpt_step, config)
      ->Iterations(iterations)
      ->Unit(benchmark::kMillisecond);
}

void register_config(const ModelConfig& config, int iterations) {
  for (Modality m : {Modality::kBody, Modality::kHand, Modality::kFace}) {
    benchmark::RegisterBenchmark((config.name + "/vq_" + modality_name(m)).c_str(), vq_step, config,
                                 m)
        ->Iterations(iterations)
        ->Unit(benchmark::kMillisecond);
  }
  register_gpt(config.name + "/text_gpt_consistency", config, iterations);
}

}  // namespace
}  // namespace t2mx::models

int main(int argc, char** argv) {
  // As t2mx-train sets them (cpu_threads.h); T2MX_STEP_OWN_BLAS_THREADS=1 leaves OpenBLAS's own
  // pool (OPENBLAS_NUM_THREADS) alone, to compare.
  const int threads = t2mx::models::env_int("T2MX_STEP_THREADS", 2);
  if (t2mx::models::env_int("T2MX_STEP_OWN_BLAS_THREADS", 0) != 0) {
    torch::set_num_threads(threads);
  } else {
    t2mx::train::configure_cpu_threads(threads);
  }
  t2mx::models::register_config(t2mx::models::small_config(), 3);
  // The same GPT step without the consistency extractors (what the GRUs cost), and with GRUs
  // that read both directions (the paper config's extractors).
  t2mx::models::ModelConfig no_consistency = t2mx::models::small_config();
  no_consistency.consistency.enabled = false;
  t2mx::models::register_gpt("small_no_consistency/text_gpt", no_consistency, 3);
  t2mx::models::ModelConfig both_directions = t2mx::models::small_config();
  both_directions.consistency.bidirectional = true;
  t2mx::models::register_gpt("small_both_directions/text_gpt_consistency", both_directions, 3);
  t2mx::models::register_config(t2mx::models::paper_config(), 1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
