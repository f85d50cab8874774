// Reading a trained run folder (what `t2mx-train all`, or `t2mx-train import-t2mgpt`, writes)
// into a FloatModel with LibTorch: the experts' decoders, codebooks and the normalisation
// statistics saved with them, the GPT with its input table folded (T2M-X's code_proj(codebook)
// rows and END/PAD vectors, or T2M-GPT's tok_emb), the text encoder (trained in the run, or a
// CLIP TorchScript export) and the tokenizer merges it was trained with. Encoders, EMA buffers,
// optimiser state, generators and the consistency extractors are not read into the model.
//
// Every check names the file and the tensor: a missing or mis-shaped tensor, configs that
// disagree between checkpoints, a GPT whose body codebook is not bit-equal to the body
// expert's (an expert retrained after the GPT), a position table that is not the sinusoidal
// formula the runtime computes. (NaN/Inf are caught by build_model_file, naming the path.)
#pragma once

#include <functional>
#include <string>

#include "converter/model_writer/float_model.h"
#include "runtime/core/result.h"

namespace t2mx::converter {

struct RunReadOptions {
  std::string run_dir;
  // TorchScript export of CLIP's text tower (training/models/text_encoder.h has the snippet);
  // required when the run holds no trained text encoder (text.trainable=0, imported T2M-GPT).
  std::string clip_path;
  // CLIP merge file the text encoder was trained with (empty: the shipped
  // assets/clip/bpe_simple_vocab_16e6.txt.gz, what t2mx-train tokenizes with).
  std::string merges_path;
  // The canonical skeleton the body features were computed on: "standin-design" (what
  // `t2mx-train data synth` poses on by default) or a .t2mxrig path (its zero-shape rest joints:
  // what `t2mx-train data import --rig` uses).
  std::string skeleton = "standin-design";
  // LibTorch's intra-op threads (0: its default). The result never depends on them.
  int threads = 0;
  // Called before each step ("reading vq_body.ckpt"), for progress lines; may be empty.
  std::function<void(const std::string&)> progress;
};

// Errors: kNotFound naming a missing checkpoint (and the command that writes it),
// kInvalidFile naming the file and tensor at fault, kInvalidArgument for options (--clip
// needed, or given for a run that has its own text encoder).
Result<FloatModel> read_run(const RunReadOptions& options);

}  // namespace t2mx::converter
