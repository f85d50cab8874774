// Text and JSON reports of a .t2mx model (see model_report.h).
#include "tools/t2mx/model_report.h"

#include <cinttypes>
#include <map>
#include <string>
#include <vector>

#include "runtime/export/json_text.h"
#include "runtime/model/model_version.h"
#include "runtime/model/tensor_view.h"
#include "runtime/model/tensor_walk.h"

namespace t2mx::tools {
namespace {

struct TensorRow {
  std::string module, path, dtype, shape;
  std::uint64_t bytes;
  bool packed;  // int8 weights in the kernels' packed layout (TensorLayout INT8_GEMM_16X4)
};

struct Totals {
  std::uint64_t tensors = 0, bytes = 0;
};

// A vector of numbers as "[a,b,c]" (a tensor's shape, a decoder's dilations).
template <typename T>
std::string list_text(const flatbuffers::Vector<T>& values) {
  std::string s = "[";
  for (flatbuffers::uoffset_t i = 0; i < values.size(); ++i) {
    if (i) s += ",";
    s += std::to_string(values.Get(i));
  }
  return s + "]";
}

std::string str(const flatbuffers::String* s) {
  return s ? std::string(s->c_str(), s->size()) : "";
}

using exporter::json_string;

// Everything the report needs, gathered once for both formats.
struct Report {
  std::vector<TensorRow> tensors;
  std::map<std::string, Totals> per_module, per_dtype;
  std::vector<std::string> module_order;
  Totals all;

  explicit Report(const model::Model& m) {
    model::for_each_tensor(
        m.file(), [&](const char* module, const char* path, const fb::Tensor& t) {
          TensorRow row{module,
                        path,
                        model::dtype_name(t.dtype()),
                        list_text(*t.shape()),
                        t.data()->size(),
                        t.layout() == fb::TensorLayout::INT8_GEMM_16X4};
          if (per_module.find(row.module) == per_module.end()) module_order.push_back(row.module);
          for (Totals* totals : {&per_module[row.module], &per_dtype[row.dtype], &all}) {
            ++totals->tensors;
            totals->bytes += row.bytes;
          }
          tensors.push_back(std::move(row));
        });
  }
};

void write_text(const model::Model& m, const char* path, std::FILE* out) {
  const fb::Model& f = m.file();
  const Report r(m);
  std::fprintf(out, "%s\n", path);
  std::fprintf(out, "  file         %zu bytes, identifier %s, schema %u.%u (this reader %u.%u)\n",
               m.size(), fb::ModelIdentifier(), m.version().major(), m.version().minor(),
               model::kSchemaMajor, model::kSchemaMinor);
  const fb::Provenance& p = *f.provenance();
  std::fprintf(out, "provenance\n");
  std::fprintf(out, "  converter    t2mx %s\n", str(p.converter_version()).c_str());
  std::fprintf(out, "  description  %s\n", str(p.description()).c_str());
  std::fprintf(out, "  weights      %s, seed %" PRIu64 "\n",
               p.random_weights() ? "RANDOM (not trained)" : "trained", p.seed());
  if (p.quantization()) {
    std::fprintf(out, "  quantization weights: %s\n", str(p.quantization()->weights()).c_str());
    std::fprintf(out, "               activations: %s\n",
                 str(p.quantization()->activations()).c_str());
    std::fprintf(out, "               calibration: %s\n",
                 str(p.quantization()->calibration()).c_str());
  }
  if (p.sources() == nullptr || p.sources()->size() == 0) {
    std::fprintf(out, "  sources      (none)\n");
  } else {
    for (const fb::SourceCheckpoint* s : *p.sources())
      std::fprintf(out, "  source       %s: %s %s\n", str(s->role()).c_str(),
                   str(s->path()).c_str(), str(s->sha256()).c_str());
  }
  std::fprintf(
      out, "model\n  fps %u, downsampling %u (frames per token), max_tokens %u, END %u, PAD %u\n",
      f.fps(), f.downsampling(), f.max_tokens(), f.end_token(), f.pad_token());
  std::fprintf(out, "  canonical skeleton: %s\n",
               f.canonical_rest_joints() ? "recorded (55 joints)" : "not recorded");
  const fb::TextEncoder& t = m.text_encoder();
  std::fprintf(out,
               "text_encoder\n  vocab %u (%u merges, SOT %u, EOT %u%s), context %u, width %u, "
               "heads %u, ff %u, layers %u, %s, embed_dim %u\n",
               t.vocab_size(), t.tokenizer()->merges()->size(), t.tokenizer()->sot_token(),
               t.tokenizer()->eot_token(), t.tokenizer()->lowercase() ? ", lowercase" : "",
               t.context_length(), t.width(), t.num_heads(), t.ff_dim(), t.blocks()->size(),
               fb::EnumNameActivation(t.activation()), t.embed_dim());
  const fb::Gpt& g = m.gpt();
  std::fprintf(out,
               "gpt\n  embed %u, heads %u, ff %u, block_size %u, %s, positions %s, cond_dim %u, "
               "token input table [%u,%u] %s, base blocks %u\n",
               g.embed_dim(), g.num_heads(), g.ff_dim(), g.block_size(),
               fb::EnumNameActivation(g.activation()),
               fb::EnumNamePositionalEncoding(g.positional_encoding()), g.cond_dim(),
               g.token_embedding()->shape()->Get(0), g.token_embedding()->shape()->Get(1),
               model::dtype_name(g.token_embedding()->dtype()), g.base_blocks()->size());
  for (const fb::GptBranch* b : *g.branches())
    std::fprintf(out, "  branch %-6s modality %s, blocks %u, head [%u,%u]\n", b->name()->c_str(),
                 model::modality_name(b->modality()), b->blocks()->size(),
                 b->head()->weight()->shape()->Get(0), b->head()->weight()->shape()->Get(1));
  for (const fb::Modality* mod : *f.modalities()) {
    const fb::VqDecoder& d = *mod->decoder();
    std::fprintf(out, "modality %s\n  feature_dim %u (%s layout v%u):",
                 model::modality_name(mod->kind()), mod->feature_dim(),
                 fb::EnumNameFeatureLayout(mod->feature_layout()), mod->layout_version());
    for (const fb::FeatureSegment* s : *mod->segments())
      std::fprintf(out, " %s[%u+%u]", s->name()->c_str(), s->offset(), s->length());
    std::fprintf(out, "\n  codebook %u x %u (%s)\n", mod->codebook_size(), mod->code_dim(),
                 model::dtype_name(mod->codebook()->dtype()));
    std::fprintf(out,
                 "  decoder width %u, down_t %u, depth %u, dilations %s, padding %s, lookahead "
                 "%u frames\n",
                 d.width(), d.down_t(), d.depth(), list_text(*d.dilations()).c_str(),
                 fb::EnumNamePaddingMode(d.padding_mode()), d.lookahead_frames());
  }
  std::fprintf(out, "tensors (%" PRIu64 ")\n", r.all.tensors);
  std::fprintf(out, "  %-62s %-6s %-14s %10s  %s\n", "name", "dtype", "shape", "bytes", "layout");
  for (const TensorRow& row : r.tensors)
    std::fprintf(out, "  %-62s %-6s %-14s %10" PRIu64 "  %s\n", row.path.c_str(), row.dtype.c_str(),
                 row.shape.c_str(), row.bytes, row.packed ? "packed" : "row-major");
  std::fprintf(out, "totals per module\n");
  for (const std::string& module : r.module_order) {
    const Totals& t2 = r.per_module.at(module);
    std::fprintf(out, "  %-14s %6" PRIu64 " tensors %12" PRIu64 " bytes\n", module.c_str(),
                 t2.tensors, t2.bytes);
  }
  std::fprintf(out, "totals per dtype\n");
  for (const auto& [dtype, t2] : r.per_dtype)
    std::fprintf(out, "  %-14s %6" PRIu64 " tensors %12" PRIu64 " bytes\n", dtype.c_str(),
                 t2.tensors, t2.bytes);
  std::fprintf(out,
               "total            %6" PRIu64 " tensors %12" PRIu64 " bytes of %zu in the file\n",
               r.all.tensors, r.all.bytes, m.size());
}

void write_json(const model::Model& m, const char* path, std::FILE* out) {
  const fb::Model& f = m.file();
  const Report r(m);
  const fb::Provenance& p = *f.provenance();
  std::string j = "{";
  auto key = [&](const char* k) { j += json_string(k) + ":"; };
  auto num = [&](const char* k, std::uint64_t v) {
    key(k);
    j += std::to_string(v) + ",";
  };
  auto text = [&](const char* k, const std::string& v) {
    key(k);
    j += json_string(v) + ",";
  };
  auto close = [&](char c) {
    if (j.back() == ',') j.pop_back();
    j += c;
  };
  text("path", path);
  num("file_bytes", m.size());
  text("identifier", fb::ModelIdentifier());
  key("version");
  j += "{";
  num("major", m.version().major());
  num("minor", m.version().minor());
  close('}');
  j += ",";
  key("provenance");
  j += "{";
  text("converter_version", str(p.converter_version()));
  text("description", str(p.description()));
  key("random_weights");
  j += p.random_weights() ? "true," : "false,";
  num("seed", p.seed());
  num("created_unix_s", p.created_unix_s());
  if (p.quantization()) {
    key("quantization");
    j += "{";
    text("weights", str(p.quantization()->weights()));
    text("activations", str(p.quantization()->activations()));
    text("calibration", str(p.quantization()->calibration()));
    close('}');
    j += ",";
  }
  key("sources");
  j += "[";
  if (p.sources())
    for (const fb::SourceCheckpoint* s : *p.sources()) {
      j += "{";
      text("role", str(s->role()));
      text("path", str(s->path()));
      text("sha256", str(s->sha256()));
      close('}');
      j += ",";
    }
  close(']');
  j += "},";
  num("fps", f.fps());
  num("downsampling", f.downsampling());
  num("max_tokens", f.max_tokens());
  num("end_token", f.end_token());
  num("pad_token", f.pad_token());
  const fb::TextEncoder& t = m.text_encoder();
  key("text_encoder");
  j += "{";
  num("vocab_size", t.vocab_size());
  num("merges", t.tokenizer()->merges()->size());
  num("sot_token", t.tokenizer()->sot_token());
  num("eot_token", t.tokenizer()->eot_token());
  num("context_length", t.context_length());
  num("width", t.width());
  num("num_heads", t.num_heads());
  num("ff_dim", t.ff_dim());
  num("layers", t.blocks()->size());
  text("activation", fb::EnumNameActivation(t.activation()));
  num("embed_dim", t.embed_dim());
  close('}');
  j += ",";
  const fb::Gpt& g = m.gpt();
  key("gpt");
  j += "{";
  num("embed_dim", g.embed_dim());
  num("num_heads", g.num_heads());
  num("ff_dim", g.ff_dim());
  num("block_size", g.block_size());
  text("activation", fb::EnumNameActivation(g.activation()));
  text("positional_encoding", fb::EnumNamePositionalEncoding(g.positional_encoding()));
  num("cond_dim", g.cond_dim());
  text("token_embedding_dtype", model::dtype_name(g.token_embedding()->dtype()));
  num("base_blocks", g.base_blocks()->size());
  key("branches");
  j += "[";
  for (const fb::GptBranch* b : *g.branches()) {
    j += "{";
    text("name", str(b->name()));
    text("modality", model::modality_name(b->modality()));
    num("blocks", b->blocks()->size());
    num("head_outputs", b->head()->weight()->shape()->Get(0));
    close('}');
    j += ",";
  }
  close(']');
  j += "},";
  key("modalities");
  j += "[";
  for (const fb::Modality* mod : *f.modalities()) {
    const fb::VqDecoder& d = *mod->decoder();
    j += "{";
    text("kind", model::modality_name(mod->kind()));
    num("feature_dim", mod->feature_dim());
    text("feature_layout", fb::EnumNameFeatureLayout(mod->feature_layout()));
    num("layout_version", mod->layout_version());
    key("segments");
    j += "[";
    for (const fb::FeatureSegment* s : *mod->segments()) {
      j += "{";
      text("name", str(s->name()));
      num("offset", s->offset());
      num("length", s->length());
      close('}');
      j += ",";
    }
    close(']');
    j += ",";
    num("codebook_size", mod->codebook_size());
    num("code_dim", mod->code_dim());
    key("decoder");
    j += "{";
    num("width", d.width());
    num("down_t", d.down_t());
    num("depth", d.depth());
    text("dilations", list_text(*d.dilations()));
    text("padding_mode", fb::EnumNamePaddingMode(d.padding_mode()));
    num("lookahead_frames", d.lookahead_frames());
    close('}');
    j += "},";
  }
  close(']');
  j += ",";
  key("tensors");
  j += "[";
  for (const TensorRow& row : r.tensors) {
    j += "{";
    text("name", row.path);
    text("module", row.module);
    text("dtype", row.dtype);
    key("shape");
    j += row.shape + ",";
    num("bytes", row.bytes);
    text("layout", row.packed ? "INT8_GEMM_16X4" : "ROW_MAJOR");
    close('}');
    j += ",";
  }
  close(']');
  j += ",";
  for (const auto& [name, totals] : {std::make_pair("totals_per_module", &r.per_module),
                                     std::make_pair("totals_per_dtype", &r.per_dtype)}) {
    key(name);
    j += "{";
    for (const auto& [k, v] : *totals) {
      key(k.c_str());
      j += "{";
      num("tensors", v.tensors);
      num("bytes", v.bytes);
      close('}');
      j += ",";
    }
    close('}');
    j += ",";
  }
  key("total");
  j += "{";
  num("tensors", r.all.tensors);
  num("bytes", r.all.bytes);
  close('}');
  j += "}";
  std::fprintf(out, "%s\n", j.c_str());
}

}  // namespace

void write_model_report(const model::Model& model, const char* path, ReportFormat format,
                        std::FILE* out) {
  if (format == ReportFormat::kJson)
    write_json(model, path, out);
  else
    write_text(model, path, out);
}

int inspect_model_file(const char* path, ReportFormat format, std::FILE* out, std::FILE* err) {
  auto loaded = model::Model::load(path);
  if (!loaded.ok()) {
    const Status& s = loaded.status();
    if (format == ReportFormat::kJson)
      std::fprintf(out, "{\"path\":%s,\"error\":{\"code\":%s,\"message\":%s}}\n",
                   json_string(path).c_str(), json_string(status_code_name(s.code())).c_str(),
                   json_string(s.message()).c_str());
    std::fprintf(err, "t2mx inspect: %s: %s\n", status_code_name(s.code()), s.message());
    return 1;
  }
  write_model_report(*loaded, path, format, out);
  return 0;
}

}  // namespace t2mx::tools
