// gzip reading through zlib's gzFile interface, which also passes plain files through.
#include "runtime/text/clip_vocabulary_file.h"

#include <zlib.h>

#include "platform/regular_file.h"

namespace t2mx {
namespace text {

Result<std::string> read_gzip_file(const char* path) {
  if (path == nullptr) return Status::error(StatusCode::kInvalidArgument, "path is null");
  // Opened without blocking and checked to be a regular file (a FIFO would hang gzopen).
  T2MX_ASSIGN_OR_RETURN(platform::RegularFile regular, platform::RegularFile::open(path));
  gzFile file = gzdopen(regular.descriptor(), "rb");
  if (file == nullptr) {
    return Status::error(StatusCode::kIoError, "cannot read '%s' as gzip", path);
  }
  regular.release();  // gzclose closes the descriptor
  std::string content;
  char chunk[1 << 16];
  for (;;) {
    const int n = gzread(file, chunk, sizeof(chunk));
    if (n < 0) {
      int code = 0;
      const char* message = gzerror(file, &code);
      Status status = Status::error(StatusCode::kInvalidFile, "'%s': gzip data is corrupt (%s)",
                                    path, message != nullptr ? message : "unknown");
      gzclose(file);
      return status;
    }
    if (n == 0) break;
    if (content.size() + static_cast<size_t>(n) > kMaxVocabularyTextBytes) {
      gzclose(file);
      return Status::error(StatusCode::kOutOfRange,
                           "'%s' inflates to more than %zu bytes (CLIP's merges are 1.4 MB)", path,
                           kMaxVocabularyTextBytes);
    }
    content.append(chunk, static_cast<size_t>(n));
  }
  // A stream cut short reads as end of file without an error; gzclose reports it.
  if (gzclose(file) != Z_OK) {
    return Status::error(StatusCode::kInvalidFile, "'%s': gzip data is truncated or corrupt", path);
  }
  return content;
}

Result<std::vector<std::string>> read_clip_merges(const char* path, int32_t max_merges) {
  T2MX_ASSIGN_OR_RETURN(const std::string text, read_gzip_file(path));
  std::vector<std::string> merges;
  for (std::string_view line : merge_lines(text, max_merges)) merges.emplace_back(line);
  return merges;
}

Result<ClipTokenizer> load_clip_tokenizer(const char* path, const TokenizerOptions& options) {
  T2MX_ASSIGN_OR_RETURN(const std::string text, read_gzip_file(path));
  Result<ClipTokenizer> tokenizer = ClipTokenizer::from_merge_text(text, options);
  if (!tokenizer.ok()) return tokenizer.status().with_context("%s", path);
  return tokenizer;
}

}  // namespace text
}  // namespace t2mx
