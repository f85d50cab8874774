# runtime/vq: the VQ decoders, streamed token by token with the frames of the whole-sequence
# decode; t2mx's own kernels (int8 taps in place from the file).
add_library(t2mx_vq STATIC decoder_conv.cc streaming_decoder.cc)
target_link_libraries(t2mx_vq PUBLIC t2mx_core t2mx_kernels t2mx_model)
t2mx_runtime_library(t2mx_vq)
