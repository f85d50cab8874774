// Walks the module tree of a verified model, naming each tensor by its field path.
#include "runtime/model/tensor_walk.h"

#include "runtime/model/field_path.h"

namespace t2mx::model {
namespace {

class TensorWalk {
 public:
  TensorWalk(const TensorVisitor& visit) : visit_(visit) {}

  void model(const fb::Model& m) {
    module_ = "text_encoder";
    text_encoder(*m.text_encoder());
    module_ = "gpt";
    gpt(*m.gpt());
    for (flatbuffers::uoffset_t i = 0; i < m.modalities()->size(); ++i) {
      const fb::Modality& mod = *m.modalities()->Get(i);
      module_ = mod.kind() == fb::ModalityKind::BODY   ? "body"
                : mod.kind() == fb::ModalityKind::HAND ? "hand"
                                                       : "face";
      auto f = path_.field("modalities");
      auto index = path_.index(i);
      modality(mod);
    }
  }

 private:
  void tensor(const char* name, const fb::Tensor* t) {
    if (t == nullptr) return;
    auto f = path_.field(name);
    visit_(module_, path_.c_str(), *t);
  }
  template <typename Layer>
  void weighted(const char* name, const Layer* layer) {
    if (layer == nullptr) return;
    auto f = path_.field(name);
    tensor("weight", layer->weight());
    tensor("bias", layer->bias());
  }
  void layer_norm(const char* name, const fb::LayerNorm* ln) {
    auto f = path_.field(name);
    tensor("weight", ln->weight());
    tensor("bias", ln->bias());
  }
  void blocks(const char* name,
              const flatbuffers::Vector<flatbuffers::Offset<fb::TransformerBlock>>* list) {
    auto f = path_.field(name);
    for (flatbuffers::uoffset_t i = 0; i < list->size(); ++i) {
      auto index = path_.index(i);
      const fb::TransformerBlock& b = *list->Get(i);
      layer_norm("ln1", b.ln1());
      {
        auto a = path_.field("attn");
        weighted("query", b.attn()->query());
        weighted("key", b.attn()->key());
        weighted("value", b.attn()->value());
        weighted("out", b.attn()->out());
      }
      layer_norm("ln2", b.ln2());
      auto m = path_.field("mlp");
      weighted("fc", b.mlp()->fc());
      weighted("proj", b.mlp()->proj());
    }
  }
  void text_encoder(const fb::TextEncoder& t) {
    auto f = path_.field("text_encoder");
    tensor("token_embedding", t.token_embedding());
    tensor("positional_embedding", t.positional_embedding());
    blocks("blocks", t.blocks());
    layer_norm("ln_final", t.ln_final());
    weighted("text_projection", t.text_projection());
  }
  void gpt(const fb::Gpt& g) {
    auto f = path_.field("gpt");
    weighted("cond_projection", g.cond_projection());
    tensor("token_embedding", g.token_embedding());
    blocks("base_blocks", g.base_blocks());
    auto b = path_.field("branches");
    for (flatbuffers::uoffset_t i = 0; i < g.branches()->size(); ++i) {
      auto index = path_.index(i);
      const fb::GptBranch& branch = *g.branches()->Get(i);
      blocks("blocks", branch.blocks());
      layer_norm("ln_f", branch.ln_f());
      weighted("head", branch.head());
    }
  }
  void modality(const fb::Modality& m) {
    tensor("mean", m.mean());
    tensor("std", m.std());
    tensor("codebook", m.codebook());
    auto f = path_.field("decoder");
    const fb::VqDecoder& d = *m.decoder();
    weighted("conv_in", d.conv_in());
    {
      auto s = path_.field("stages");
      for (flatbuffers::uoffset_t i = 0; i < d.stages()->size(); ++i) {
        auto index = path_.index(i);
        const fb::UpStage& stage = *d.stages()->Get(i);
        {
          auto r = path_.field("res_blocks");
          for (flatbuffers::uoffset_t j = 0; j < stage.res_blocks()->size(); ++j) {
            auto rj = path_.index(j);
            weighted("conv1", stage.res_blocks()->Get(j)->conv1());
            weighted("conv2", stage.res_blocks()->Get(j)->conv2());
          }
        }
        weighted("conv", stage.conv());
      }
    }
    weighted("conv_mid", d.conv_mid());
    weighted("conv_out", d.conv_out());
  }

  const TensorVisitor& visit_;
  const char* module_ = "";
  FieldPath path_;
};

}  // namespace

void for_each_tensor(const fb::Model& model, const TensorVisitor& visit) {
  TensorWalk(visit).model(model);
}

}  // namespace t2mx::model
