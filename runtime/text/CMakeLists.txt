# runtime/text: CLIP's byte-level BPE tokenizer (t2mx_text) and the gzip reader of CLIP's merge
# file for tools and tests (t2mx_text_file).
add_library(t2mx_text STATIC
  byte_alphabet.cc
  utf8.cc
  html_unescape.cc
  unicode_classes.cc
  clip_text_cleaning.cc
  ftfy_character_fixes.cc
  clip_pre_tokenizer.cc
  bpe_merge_table.cc
  encode_workspace.cc
  clip_tokenizer.cc)
target_link_libraries(t2mx_text PUBLIC t2mx_core PRIVATE t2mx::utf8proc)
t2mx_runtime_library(t2mx_text)

if(TARGET ZLIB::ZLIB)
  add_library(t2mx_text_file STATIC clip_vocabulary_file.cc)
  target_link_libraries(t2mx_text_file PUBLIC t2mx_text PRIVATE t2mx_platform ZLIB::ZLIB)
  t2mx_runtime_library(t2mx_text_file)
endif()
