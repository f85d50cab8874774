// T2M-GPT's VQ-VAE (encoder, EMA quantizer with reset, decoder) and the expert loss, eq. (2)-(3).
#include "training/models/vq_vae.h"

#include <cmath>

namespace t2mx::models {
namespace {

namespace F = torch::nn::functional;

// Dilations of a Resnet1D in T2M-GPT's order: growth^(depth-1), ..., growth, 1.
std::vector<int> resnet_dilations(const VqConfig& c) {
  std::vector<int> dilations(c.depth, 1);
  int dilation = 1;
  for (int d = 0; d < c.depth; ++d) {
    dilations[c.depth - 1 - d] = dilation;
    dilation *= c.dilation_growth;
  }
  return dilations;
}

// A stride-1 convolution of kernel k whose output keeps the input length.
PaddedConv1d same_conv(const VqConfig& c, int in, int out, int kernel, int dilation = 1) {
  return PaddedConv1d(in, out, kernel, 1, dilation, conv_padding(c, (kernel - 1) * dilation));
}

}  // namespace

PaddedConv1dImpl::PaddedConv1dImpl(int in_channels, int out_channels, int kernel, int stride,
                                   int dilation, ConvPad pad)
    : stride_(stride), dilation_(dilation), pad_(pad) {
  // torch.nn.Conv1d's default initialisation: kaiming_uniform(a = sqrt(5)) and
  // uniform(+-1/sqrt(fan_in)) for the bias.
  weight = register_parameter("weight", torch::empty({out_channels, in_channels, kernel}));
  bias = register_parameter("bias", torch::empty({out_channels}));
  torch::nn::init::kaiming_uniform_(weight, std::sqrt(5.0));
  const double bound = 1.0 / std::sqrt(static_cast<double>(in_channels * kernel));
  torch::nn::init::uniform_(bias, -bound, bound);
}

torch::Tensor PaddedConv1dImpl::forward(torch::Tensor x) {
  if (pad_.left != 0 || pad_.right != 0) x = F::pad(x, F::PadFuncOptions({pad_.left, pad_.right}));
  return F::conv1d(x, weight,
                   F::Conv1dFuncOptions().bias(bias).stride(stride_).dilation(dilation_));
}

ResConv1DBlockImpl::ResConv1DBlockImpl(const VqConfig& config, int width, int dilation) {
  conv1 = register_module("conv1", same_conv(config, width, width, 3, dilation));
  conv2 = register_module("conv2", same_conv(config, width, width, 1));
}

torch::Tensor ResConv1DBlockImpl::forward(torch::Tensor x) {
  return x + conv2(torch::relu(conv1(torch::relu(x))));
}

Resnet1DImpl::Resnet1DImpl(const VqConfig& config, int width) {
  model = register_module("model", torch::nn::Sequential());
  for (int dilation : resnet_dilations(config))
    model->push_back(ResConv1DBlock(config, width, dilation));
}

torch::Tensor Resnet1DImpl::forward(torch::Tensor x) {
  return model->forward(x);
}

VqEncoderImpl::VqEncoderImpl(const VqConfig& c) {
  model = register_module("model", torch::nn::Sequential());
  model->push_back(same_conv(c, c.input_dim, c.width, 3));  // 0
  model->push_back(torch::nn::ReLU());                      // 1
  for (int stage = 0; stage < c.down_t; ++stage) {          // 2 .. 1 + down_t
    SequentialStage down;
    // k=4, s=2, padding 1 each side when symmetric: halves the length.
    down->push_back(PaddedConv1d(c.width, c.width, 4, 2, 1, conv_padding(c, 2)));
    down->push_back(Resnet1D(c, c.width));
    model->push_back(down);
  }
  model->push_back(same_conv(c, c.width, c.code_dim, 3));  // 2 + down_t
}

torch::Tensor VqEncoderImpl::forward(torch::Tensor x) {
  return model->forward(x);
}

VqDecoderImpl::VqDecoderImpl(const VqConfig& c) {
  model = register_module("model", torch::nn::Sequential());
  model->push_back(same_conv(c, c.code_dim, c.width, 3));  // 0
  model->push_back(torch::nn::ReLU());                     // 1
  for (int stage = 0; stage < c.down_t; ++stage) {         // 2 .. 1 + down_t
    SequentialStage up;
    up->push_back(Resnet1D(c, c.width));
    up->push_back(torch::nn::Upsample(
        torch::nn::UpsampleOptions().scale_factor(std::vector<double>{2.0}).mode(torch::kNearest)));
    up->push_back(same_conv(c, c.width, c.width, 3));
    model->push_back(up);
  }
  model->push_back(same_conv(c, c.width, c.width, 3));      // 2 + down_t
  model->push_back(torch::nn::ReLU());                      // 3 + down_t
  model->push_back(same_conv(c, c.width, c.input_dim, 3));  // 4 + down_t
}

torch::Tensor VqDecoderImpl::forward(torch::Tensor x) {
  return model->forward(x);
}

EmaQuantizerImpl::EmaQuantizerImpl(int codebook_size, int code_dim, float decay)
    : codebook_size_(codebook_size), code_dim_(code_dim), decay_(decay) {
  codebook = register_buffer("codebook", torch::zeros({codebook_size, code_dim}));
  code_sum = register_buffer("code_sum", torch::zeros({codebook_size, code_dim}));
  code_count = register_buffer("code_count", torch::zeros({codebook_size}));
  initialized = register_buffer("initialized", torch::zeros({}));
}

torch::Tensor EmaQuantizerImpl::tile(const torch::Tensor& flat) const {
  const int64_t rows = flat.size(0);
  if (rows >= codebook_size_) return flat;
  const int64_t repeats = (codebook_size_ + rows - 1) / rows;
  const double std = 0.01 / std::sqrt(static_cast<double>(code_dim_));
  torch::Tensor out = flat.repeat({repeats, 1});
  return out + torch::randn_like(out) * std;
}

torch::Tensor EmaQuantizerImpl::quantize(const torch::Tensor& flat) const {
  // ||x - c||^2 = ||x||^2 - 2 x.c + ||c||^2; the ||x||^2 term does not change the argmin.
  const torch::Tensor code_norms = codebook.pow(2).sum(1);
  const torch::Tensor distance = -2.0 * flat.matmul(codebook.t()) + code_norms.unsqueeze(0);
  // Among codes equally near up to rounding, the first: repeated codewords (a first batch or a
  // reset that draws repeated latents, e.g. still frames) would otherwise be chosen by the last
  // bits of the product, which change with the matrix's shape (a batch split over processes) and
  // decide which copy counts as used.
  const torch::Tensor nearest = std::get<0>(distance.min(1, /*keepdim=*/true));
  const torch::Tensor tolerance = 1e-5 * (flat.pow(2).sum(1, true) + code_norms.max());
  return (distance <= nearest + tolerance).to(torch::kFloat).argmax(1);
}

torch::Tensor EmaQuantizerImpl::dequantize(const torch::Tensor& codes) const {
  return F::embedding(codes, codebook);
}

void EmaQuantizerImpl::update_codebook(const torch::Tensor& flat, const torch::Tensor& codes) {
  torch::NoGradGuard no_grad;
  const torch::Tensor one_hot = torch::zeros({codebook_size_, flat.size(0)}, flat.options())
                                    .scatter_(0, codes.view({1, -1}), 1.0);
  const torch::Tensor batch_sum = one_hot.matmul(flat);  // (K, d)
  const torch::Tensor batch_count = one_hot.sum(1);      // (K)
  const torch::Tensor tiled = tile(flat);
  const torch::Tensor random_latents = tiled.index_select(
      0, torch::randperm(tiled.size(0), codes.options()).slice(0, 0, codebook_size_));
  code_sum.mul_(decay_).add_(batch_sum, 1.0 - decay_);
  code_count.mul_(decay_).add_(batch_count, 1.0 - decay_);
  const torch::Tensor used = (code_count >= 1.0).to(flat.dtype()).unsqueeze(1);
  const torch::Tensor mean = code_sum / code_count.unsqueeze(1);
  codebook.copy_(used * mean + (1.0 - used) * random_latents);
}

QuantizerOutput EmaQuantizerImpl::forward(const torch::Tensor& latents,
                                          const torch::Tensor& sample_mask) {
  const int64_t batch = latents.size(0);
  const int64_t steps = latents.size(2);
  const torch::Tensor flat = latents.permute({0, 2, 1}).reshape({-1, code_dim_});  // (B*T', d)
  // Per-process masks would give the processes different row counts to gather.
  TORCH_CHECK(collective_ == nullptr || !sample_mask.defined(),
              "a data-parallel quantizer takes no sample mask");
  // Data-parallel training: every process gathers the global batch's latents (one collective),
  // quantizes them and updates the codebook from them exactly as one process with the whole
  // batch does; this process's rows take their codes.
  const bool global = collective_ != nullptr && is_training();
  torch::Tensor valid_flat = global ? collective_->gather_rows(flat.detach()) : flat.detach();
  if (sample_mask.defined()) {
    const torch::Tensor index = sample_mask.nonzero().view({-1});
    valid_flat =
        latents.detach().index_select(0, index).permute({0, 2, 1}).reshape({-1, code_dim_});
  }
  if (is_training() && valid_flat.size(0) > 0 && initialized.item<float>() == 0.0f) {
    torch::NoGradGuard no_grad;
    codebook.copy_(tile(valid_flat).slice(0, 0, codebook_size_));
    code_sum.copy_(codebook);
    code_count.fill_(1.0);
    initialized.fill_(1.0);
  }
  QuantizerOutput out;
  torch::Tensor all_codes;  // of valid_flat when global, else of this batch's rows
  {
    torch::NoGradGuard no_grad;
    all_codes = quantize(global ? valid_flat : flat.detach());
  }
  const int64_t rows = flat.size(0);
  const torch::Tensor codes =
      global ? all_codes.slice(0, collective_->rank() * rows, (collective_->rank() + 1) * rows)
             : all_codes;
  out.codes = codes.view({batch, steps});
  out.codewords = dequantize(out.codes).permute({0, 2, 1}).detach();  // before the update (T2M-GPT)
  out.latents = latents;
  out.quantized = latents + (out.codewords - latents).detach();

  torch::Tensor valid_codes = global ? all_codes : out.codes;
  if (sample_mask.defined())
    valid_codes = out.codes.index_select(0, sample_mask.nonzero().view({-1}));
  valid_codes = valid_codes.reshape({-1});
  if (is_training() && valid_codes.numel() > 0) update_codebook(valid_flat, valid_codes);
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor histogram =
        torch::bincount(valid_codes, {}, codebook_size_).to(torch::kFloat);
    const torch::Tensor probability = histogram / histogram.sum().clamp_min(1.0);
    out.perplexity = torch::exp(-(probability * torch::log(probability + 1e-7)).sum());
    out.active_codes = (code_count >= 1.0).sum().to(torch::kFloat);
  }
  return out;
}

VqVaeImpl::VqVaeImpl(const VqConfig& config) : config_(config) {
  encoder = register_module("encoder", VqEncoder(config));
  quantizer = register_module(
      "quantizer", EmaQuantizer(config.codebook_size, config.code_dim, config.ema_decay));
  decoder = register_module("decoder", VqDecoder(config));
}

VqOutput VqVaeImpl::forward(const torch::Tensor& motion, const torch::Tensor& sample_mask) {
  VqOutput out;
  out.quantizer = quantizer(encoder(motion.permute({0, 2, 1})), sample_mask);
  out.reconstruction = decoder(out.quantizer.quantized).permute({0, 2, 1});
  return out;
}

torch::Tensor VqVaeImpl::encode(const torch::Tensor& motion) {
  const torch::Tensor latents = encoder(motion.permute({0, 2, 1}));
  const torch::Tensor flat = latents.permute({0, 2, 1}).reshape({-1, config_.code_dim});
  return quantizer->quantize(flat).view({latents.size(0), latents.size(2)});
}

torch::Tensor VqVaeImpl::decode(const torch::Tensor& codes) {
  return decode_latents(quantizer->dequantize(codes).permute({0, 2, 1}));
}

torch::Tensor VqVaeImpl::decode_latents(const torch::Tensor& latents) {
  return decoder(latents).permute({0, 2, 1});
}

torch::Tensor masked_sample_mean(const torch::Tensor& per_sample, const torch::Tensor& mask) {
  if (!mask.defined()) return per_sample.mean();
  // index_select, not a multiply: a masked-out NaN or inf stays out of the value and gradient.
  const torch::Tensor selected = per_sample.index_select(0, mask.nonzero().view({-1}));
  return selected.sum() / std::max<int64_t>(1, selected.size(0));
}

VqLoss vq_loss(const VqConfig& config, const torch::Tensor& motion, const VqOutput& output,
               const torch::Tensor& sample_mask) {
  const auto per_sample = [](const torch::Tensor& elementwise) {
    return elementwise.flatten(1).mean(1);
  };
  const torch::Tensor& prediction = output.reconstruction;
  VqLoss loss;
  // Eq. (3), first term: smooth L1 over every feature (T2M-GPT's ReConsLoss).
  loss.reconstruction = masked_sample_mean(
      per_sample(F::smooth_l1_loss(prediction, motion,
                                   F::SmoothL1LossFuncOptions().reduction(torch::kNone))),
      sample_mask);
  // Eq. (2), commitment: beta * ||z - sg(z_hat)||^2 (the codebook term is the EMA update).
  loss.commitment = masked_sample_mean(
      per_sample((output.quantizer.latents - output.quantizer.codewords).pow(2)), sample_mask);
  // Eq. (3), alpha term on the configured velocity block.
  if (config.velocity_alpha != 0.0f && config.velocity_end > config.velocity_begin) {
    const int64_t width = config.velocity_end - config.velocity_begin;
    loss.velocity = masked_sample_mean(
        per_sample(F::smooth_l1_loss(prediction.narrow(2, config.velocity_begin, width),
                                     motion.narrow(2, config.velocity_begin, width),
                                     F::SmoothL1LossFuncOptions().reduction(torch::kNone))),
        sample_mask);
  } else {
    loss.velocity = torch::zeros({}, motion.options());
  }
  loss.total = loss.reconstruction + config.commit_beta * loss.commitment +
               config.velocity_alpha * loss.velocity;
  return loss;
}

}  // namespace t2mx::models
