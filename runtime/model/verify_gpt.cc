// Semantic check of the GPT: configuration, condition projection, the body-token input table,
// base blocks,
// and each branch (unique name, a modality the file has, blocks, ln_f, head [K + 1, E]).
#include <cstring>

#include "runtime/model/model_limits.h"
#include "runtime/model/verify_context.h"

namespace t2mx::model {
namespace {

// The folded input table: one row per body token id 0..K+1 (schema Gpt.token_embedding).
Status verify_token_embedding(VerifyContext& ctx, const fb::Gpt& gpt, const fb::Modality& body) {
  auto f = ctx.path.field("token_embedding");
  return check_tensor(ctx, gpt.token_embedding(), kWeightDTypes,
                      {body.codebook_size() + 2, gpt.embed_dim()});
}

Status verify_branch(VerifyContext& ctx, const fb::Model& model, const fb::Gpt& gpt,
                     flatbuffers::uoffset_t index) {
  auto scope = ctx.path.field("branches");
  auto at = ctx.path.index(index);
  const fb::GptBranch& branch = *gpt.branches()->Get(index);
  {
    auto f = ctx.path.field("name");
    if (branch.name()->size() == 0) return ctx.fail("empty");
    for (flatbuffers::uoffset_t j = 0; j < index; ++j) {
      const flatbuffers::String* other = gpt.branches()->Get(j)->name();
      if (other->size() == branch.name()->size() &&
          std::memcmp(other->data(), branch.name()->data(), other->size()) == 0)
        return ctx.fail("'%s' repeats branches[%u]", branch.name()->c_str(), j);
    }
  }
  const fb::Modality* modality = find_modality(model, branch.modality());
  if (modality == nullptr) {
    auto f = ctx.path.field("modality");
    if (static_cast<int>(branch.modality()) < 0 ||
        static_cast<int>(branch.modality()) > static_cast<int>(fb::ModalityKind::MAX))
      return ctx.unknown_enum("ModalityKind", static_cast<int>(branch.modality()));
    return ctx.fail("%s, but the file has no such modality",
                    fb::EnumNameModalityKind(branch.modality()));
  }
  T2MX_RETURN_IF_ERROR(check_blocks(ctx, "blocks", branch.blocks(), gpt.embed_dim(), gpt.ff_dim()));
  {
    auto f = ctx.path.field("ln_f");
    T2MX_RETURN_IF_ERROR(check_layer_norm(ctx, branch.ln_f(), gpt.embed_dim()));
  }
  auto f = ctx.path.field("head");
  return check_linear(ctx, branch.head(), modality->codebook_size() + 1, gpt.embed_dim(),
                      BiasRule::kNone);
}

}  // namespace

Status verify_gpt(VerifyContext& ctx, const fb::Model& model, const fb::Gpt& gpt) {
  auto scope = ctx.path.field("gpt");
  const std::pair<const char*, std::uint32_t> sizes[] = {
      {"embed_dim", gpt.embed_dim()}, {"num_heads", gpt.num_heads()}, {"ff_dim", gpt.ff_dim()}};
  for (const auto& [name, value] : sizes) {
    if (value == 0) {
      auto f = ctx.path.field(name);
      return ctx.fail("0, expected >= 1");
    }
  }
  if (gpt.embed_dim() % gpt.num_heads() != 0) {
    auto f = ctx.path.field("num_heads");
    return ctx.fail("%u does not divide embed_dim %u", gpt.num_heads(), gpt.embed_dim());
  }
  T2MX_RETURN_IF_ERROR(check_activation(ctx, gpt.activation()));
  if (gpt.block_size() < static_cast<std::uint64_t>(model.max_tokens()) + 1) {
    auto f = ctx.path.field("block_size");
    return ctx.fail("%u, expected >= max_tokens + 1 = %llu", gpt.block_size(),
                    static_cast<unsigned long long>(model.max_tokens()) + 1);
  }
  if (gpt.block_size() > kMaxBlockSize) {
    auto f = ctx.path.field("block_size");
    return ctx.fail("%u, expected <= %u", gpt.block_size(), kMaxBlockSize);
  }
  if (gpt.positional_encoding() != fb::PositionalEncoding::SINUSOIDAL) {
    auto f = ctx.path.field("positional_encoding");
    return ctx.unknown_enum("PositionalEncoding", static_cast<int>(gpt.positional_encoding()));
  }
  const std::uint32_t text_dim = model.text_encoder()->embed_dim();
  if (gpt.cond_dim() != text_dim) {
    auto f = ctx.path.field("cond_dim");
    return ctx.fail("%u, expected text_encoder.embed_dim %u", gpt.cond_dim(), text_dim);
  }
  {
    auto f = ctx.path.field("cond_projection");
    T2MX_RETURN_IF_ERROR(check_linear(ctx, gpt.cond_projection(), gpt.embed_dim(), gpt.cond_dim(),
                                      BiasRule::kOptional));
  }
  const fb::Modality* body = find_modality(model, fb::ModalityKind::BODY);
  T2MX_RETURN_IF_ERROR(verify_token_embedding(ctx, gpt, *body));
  T2MX_RETURN_IF_ERROR(
      check_blocks(ctx, "base_blocks", gpt.base_blocks(), gpt.embed_dim(), gpt.ff_dim()));
  if (gpt.branches()->size() == 0) {
    auto f = ctx.path.field("branches");
    return ctx.fail("empty, expected at least a body branch");
  }
  bool has_body_branch = false;
  for (flatbuffers::uoffset_t i = 0; i < gpt.branches()->size(); ++i) {
    T2MX_RETURN_IF_ERROR(verify_branch(ctx, model, gpt, i));
    has_body_branch |= gpt.branches()->Get(i)->modality() == fb::ModalityKind::BODY;
  }
  if (!has_body_branch) {
    auto f = ctx.path.field("branches");
    return ctx.fail("no BODY branch (the body tokens drive the GPT)");
  }
  return Status::success();
}

}  // namespace t2mx::model
