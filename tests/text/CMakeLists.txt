# tests/text: the CLIP tokenizer against CLIP's own ids (data/clip_tokenizer_cases.jsonl) and
# reference ids (data/reference_cases.jsonl, from make_reference_cases.py), its parts one by
# one, and a benchmark of encoding one sentence.
if(TARGET t2mx_text_file)
  t2mx_add_test(text_test
    SOURCES clip_tokenizer_test.cc text_cleaning_test.cc tokenizer_cases.cc
    LIBS t2mx_text t2mx_text_file t2mx_test_support t2mx::utf8proc)

  t2mx_add_benchmark(text_benchmark SOURCES text_benchmark.cc LIBS t2mx_text t2mx_text_file)
  if(TARGET text_benchmark)
    target_compile_definitions(text_benchmark PRIVATE
      T2MX_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
