// Semantic check of one modality: kind and feature size, feature layout, normalisation
// statistics, codebook, and the VQ decoder against its own configuration.
#include "runtime/model/model_limits.h"
#include "runtime/model/verify_context.h"

namespace t2mx::model {
namespace {

std::uint32_t expected_feature_dim(fb::ModalityKind kind, fb::FeatureLayout layout) {
  if (layout == fb::FeatureLayout::HUMANML3D_263) return kind == fb::ModalityKind::BODY ? 263 : 0;
  switch (kind) {
    case fb::ModalityKind::BODY:
      return 260;
    case fb::ModalityKind::HAND:
      return 180;
    case fb::ModalityKind::FACE:
      return 56;
  }
  return 0;
}

Status verify_segments(VerifyContext& ctx, const fb::Modality& m) {
  auto scope = ctx.path.field("segments");
  std::uint64_t next = 0;
  for (flatbuffers::uoffset_t i = 0; i < m.segments()->size(); ++i) {
    auto index = ctx.path.index(i);
    const fb::FeatureSegment* s = m.segments()->Get(i);
    if (s->name()->size() == 0) return ctx.fail("empty name");
    if (s->length() == 0) return ctx.fail("'%s' has length 0", s->name()->c_str());
    if (s->offset() != next)
      return ctx.fail("'%s' starts at %u, expected %llu (segments are sorted, contiguous)",
                      s->name()->c_str(), s->offset(), static_cast<unsigned long long>(next));
    next += s->length();
    if (next > m.feature_dim())
      return ctx.fail("'%s' ends at %llu, past feature_dim %u", s->name()->c_str(),
                      static_cast<unsigned long long>(next), m.feature_dim());
  }
  if (next != m.feature_dim())
    return ctx.fail("cover %llu features, expected feature_dim %u",
                    static_cast<unsigned long long>(next), m.feature_dim());
  return Status::success();
}

Status verify_decoder(VerifyContext& ctx, const fb::Model& model, const fb::Modality& m) {
  auto scope = ctx.path.field("decoder");
  const fb::VqDecoder& d = *m.decoder();
  const std::uint32_t w = d.width();
  if (w == 0) {
    auto f = ctx.path.field("width");
    return ctx.fail("0, expected >= 1");
  }
  if (d.down_t() >= 31 || (1u << d.down_t()) != model.downsampling()) {
    auto f = ctx.path.field("down_t");
    return ctx.fail("%u, expected 2^down_t == downsampling %u", d.down_t(), model.downsampling());
  }
  if (d.depth() == 0 || d.dilations()->size() != d.depth()) {
    auto f = ctx.path.field("dilations");
    return ctx.fail("%u entries for depth %u, expected depth >= 1 entries", d.dilations()->size(),
                    d.depth());
  }
  for (flatbuffers::uoffset_t i = 0; i < d.dilations()->size(); ++i) {
    if (d.dilations()->Get(i) == 0 || d.dilations()->Get(i) > 4096) {
      auto f = ctx.path.field("dilations");
      auto index = ctx.path.index(i);
      return ctx.fail("%u, expected 1..4096", d.dilations()->Get(i));
    }
  }
  {
    auto f = ctx.path.field("padding_mode");
    if (static_cast<int>(d.padding_mode()) < 0 ||
        static_cast<int>(d.padding_mode()) > static_cast<int>(fb::PaddingMode::MAX))
      return ctx.unknown_enum("PaddingMode", static_cast<int>(d.padding_mode()));
  }
  if (d.padding_mode() == fb::PaddingMode::SYMMETRIC && d.lookahead_frames() != 0) {
    auto f = ctx.path.field("lookahead_frames");
    return ctx.fail("%u with SYMMETRIC padding, expected 0", d.lookahead_frames());
  }
  if (d.lookahead_frames() > kMaxLookaheadFrames) {
    auto f = ctx.path.field("lookahead_frames");
    return ctx.fail("%u, expected <= %u", d.lookahead_frames(), kMaxLookaheadFrames);
  }
  {
    auto f = ctx.path.field("conv_in");
    T2MX_RETURN_IF_ERROR(check_conv1d(ctx, d.conv_in(), w, m.code_dim(), 3, 1));
  }
  {
    auto f = ctx.path.field("stages");
    if (d.stages()->size() != d.down_t())
      return ctx.fail("%u entries, expected down_t %u", d.stages()->size(), d.down_t());
    for (flatbuffers::uoffset_t s = 0; s < d.stages()->size(); ++s) {
      auto index = ctx.path.index(s);
      const fb::UpStage* stage = d.stages()->Get(s);
      {
        auto r = ctx.path.field("res_blocks");
        if (stage->res_blocks()->size() != d.depth())
          return ctx.fail("%u entries, expected depth %u", stage->res_blocks()->size(), d.depth());
        for (flatbuffers::uoffset_t b = 0; b < stage->res_blocks()->size(); ++b) {
          auto bi = ctx.path.index(b);
          const fb::ResBlock* block = stage->res_blocks()->Get(b);
          {
            auto c = ctx.path.field("conv1");
            T2MX_RETURN_IF_ERROR(check_conv1d(ctx, block->conv1(), w, w, 3, d.dilations()->Get(b)));
          }
          auto c = ctx.path.field("conv2");
          T2MX_RETURN_IF_ERROR(check_conv1d(ctx, block->conv2(), w, w, 1, 1));
        }
      }
      auto c = ctx.path.field("conv");
      T2MX_RETURN_IF_ERROR(check_conv1d(ctx, stage->conv(), w, w, 3, 1));
    }
  }
  {
    auto f = ctx.path.field("conv_mid");
    T2MX_RETURN_IF_ERROR(check_conv1d(ctx, d.conv_mid(), w, w, 3, 1));
  }
  auto f = ctx.path.field("conv_out");
  return check_conv1d(ctx, d.conv_out(), m.feature_dim(), w, 3, 1);
}

}  // namespace

Status verify_modality(VerifyContext& ctx, const fb::Model& model, const fb::Modality& m) {
  if (static_cast<int>(m.kind()) < 0 || m.kind() > fb::ModalityKind::MAX) {
    auto f = ctx.path.field("kind");
    return ctx.unknown_enum("ModalityKind", static_cast<int>(m.kind()));
  }
  if (static_cast<int>(m.feature_layout()) < 0 || m.feature_layout() > fb::FeatureLayout::MAX) {
    auto f = ctx.path.field("feature_layout");
    return ctx.unknown_enum("FeatureLayout", static_cast<int>(m.feature_layout()));
  }
  const std::uint32_t expected_dim = expected_feature_dim(m.kind(), m.feature_layout());
  if (expected_dim == 0) {
    auto f = ctx.path.field("feature_layout");
    return ctx.fail("%s, but only BODY has that layout",
                    fb::EnumNameFeatureLayout(m.feature_layout()));
  }
  if (m.layout_version() != 1) {
    auto f = ctx.path.field("layout_version");
    return ctx.fail("%u, this reader knows version 1 of %s", m.layout_version(),
                    fb::EnumNameFeatureLayout(m.feature_layout()));
  }
  if (m.feature_dim() != expected_dim) {
    auto f = ctx.path.field("feature_dim");
    return ctx.fail("%u, expected %u for %s with the %s layout", m.feature_dim(), expected_dim,
                    fb::EnumNameModalityKind(m.kind()),
                    fb::EnumNameFeatureLayout(m.feature_layout()));
  }
  T2MX_RETURN_IF_ERROR(verify_segments(ctx, m));
  const std::pair<const char*, const fb::Tensor*> stats[] = {{"mean", m.mean()}, {"std", m.std()}};
  for (const auto& [name, tensor] : stats) {
    auto f = ctx.path.field(name);
    T2MX_RETURN_IF_ERROR(check_tensor(ctx, tensor, kFp32Only, {m.feature_dim()}));
    T2MX_RETURN_IF_ERROR(check_fp32_values(ctx, tensor, tensor == m.std()));
  }
  if (m.codebook_size() == 0 || m.codebook_size() >= (1u << 24)) {
    auto f = ctx.path.field("codebook_size");
    return ctx.fail("%u, expected 1..2^24-1", m.codebook_size());
  }
  if (m.codebook_size() != model.end_token()) {
    auto f = ctx.path.field("codebook_size");
    return ctx.fail("%u, expected end_token %u (END = K, the same K for every modality)",
                    m.codebook_size(), model.end_token());
  }
  if (m.code_dim() == 0) {
    auto f = ctx.path.field("code_dim");
    return ctx.fail("0, expected >= 1");
  }
  {
    auto f = ctx.path.field("codebook");
    T2MX_RETURN_IF_ERROR(
        check_tensor(ctx, m.codebook(), kFloatDTypes, {m.codebook_size(), m.code_dim()}));
  }
  return verify_decoder(ctx, model, m);
}

}  // namespace t2mx::model
