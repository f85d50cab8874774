// The fp32 kernels with NeonLanes (baseline AArch64 NEON): the same bits as the reference
// table (float_kernels_impl.h).
#include "runtime/kernels/arm/float_lanes_neon.h"
#include "runtime/kernels/float_kernels.h"
#include "runtime/kernels/float_kernels_impl.h"

namespace t2mx::kernels::arm {

extern const FloatKernels kFloatKernelsNeon = {
    "neon",
    &layer_norm_impl<NeonLanes>,
    &softmax_rows_impl<NeonLanes>,
    &gelu_erf_impl<NeonLanes>,
    &quick_gelu_impl<NeonLanes>,
    &attention_step_impl<NeonLanes>,
    &attention_causal_rows_impl<NeonLanes>,
    &linear_f32_impl<NeonLanes>,
    &linear_f16_impl<NeonLanes>,
};

}  // namespace t2mx::kernels::arm
