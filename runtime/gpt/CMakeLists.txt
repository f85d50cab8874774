# runtime/gpt: the device half of text -> tokens: the text encoder, the multi-indexing GPT step
# with KV caches in one arena, and the seeded sampler. Runs only t2mx's own kernels.
add_library(t2mx_gpt STATIC
  dense_layer.cc
  exact_math.cc
  gpt_model.cc
  gpt_session.cc
  token_generator.cc
  token_sampler.cc)
target_link_libraries(t2mx_gpt PUBLIC t2mx_core t2mx_platform t2mx_arena t2mx_kernels t2mx_model
                                      t2mx_text)
t2mx_runtime_library(t2mx_gpt)
