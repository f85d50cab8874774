// The fp32 kernels with Avx2Lanes (compiled with -mavx2 -mfma -mf16c; called only when the CPU
// has them): the same bits as the reference table (float_kernels_impl.h).
#include "runtime/kernels/float_kernels.h"
#include "runtime/kernels/float_kernels_impl.h"
#include "runtime/kernels/x86/float_lanes_avx2.h"

namespace t2mx::kernels::x86 {

extern const FloatKernels kFloatKernelsAvx2 = {
    "avx2",
    &layer_norm_impl<Avx2Lanes>,
    &softmax_rows_impl<Avx2Lanes>,
    &gelu_erf_impl<Avx2Lanes>,
    &quick_gelu_impl<Avx2Lanes>,
    &attention_step_impl<Avx2Lanes>,
    &attention_causal_rows_impl<Avx2Lanes>,
    &linear_f32_impl<Avx2Lanes>,
    &linear_f16_impl<Avx2Lanes>,
};

}  // namespace t2mx::kernels::x86
