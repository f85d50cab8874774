// The GPT's and text encoder's dense layers, and the decoders' convolutions, with the
// converter's paths for them (the paths
// `--keep-float` matches and the report prints, e.g. "gpt.base_blocks.0.attn.query"), in the
// model's order: one list the accuracy report and the calibration both walk.
#pragma once

#include <string>
#include <vector>

#include "runtime/gpt/gpt_model.h"
#include "runtime/vq/streaming_decoder.h"

namespace t2mx::converter {

struct NamedDenseLayer {
  std::string path;
  const gpt::DenseLayer* layer = nullptr;
};

std::vector<NamedDenseLayer> named_dense_layers(const gpt::GptModel& model);

// The converter's path of each of `decoder`'s convolutions, in DecoderModel::convs() order
// (conv_in, each stage's res_blocks.B.conv1 / conv2 and conv, conv_mid, conv_out), e.g.
// "modalities.body.decoder.stages.0.res_blocks.1.conv1". `modality`: "body", "hand", "face".
std::vector<std::string> decoder_conv_paths(const vq::DecoderModel& decoder,
                                            const std::string& modality);

// The layers that read one tensor and so must share one input quantization (the verifier's
// rule): a block's query, key and value read ln1's output. The group of `path` is its path with
// the last component cut for those three, the path itself for every other layer.
std::string input_group(const std::string& path);

}  // namespace t2mx::converter
