// TensorView construction and dtype names.
#include "runtime/model/tensor_view.h"

namespace t2mx::model {

std::size_t dtype_size(fb::DType dtype) {
  switch (dtype) {
    case fb::DType::INT8:
      return 1;
    case fb::DType::INT32:
      return 4;
    case fb::DType::FP16:
      return 2;
    case fb::DType::FP32:
      return 4;
  }
  return 0;
}

const char* dtype_name(fb::DType dtype) {
  switch (dtype) {
    case fb::DType::INT8:
      return "int8";
    case fb::DType::INT32:
      return "int32";
    case fb::DType::FP16:
      return "fp16";
    case fb::DType::FP32:
      return "fp32";
  }
  return "unknown";
}

const char* modality_name(fb::ModalityKind kind) {
  switch (kind) {
    case fb::ModalityKind::BODY:
      return "body";
    case fb::ModalityKind::HAND:
      return "hand";
    case fb::ModalityKind::FACE:
      return "face";
  }
  return "unknown";
}

TensorView view_of(const fb::Tensor* tensor) {
  TensorView v;
  if (tensor == nullptr) return v;
  v.dtype = tensor->dtype();
  if (tensor->shape() != nullptr) {
    v.shape = tensor->shape()->data();
    v.rank = tensor->shape()->size();
  }
  if (tensor->scales() != nullptr && tensor->scales()->size() > 0)
    v.scales = tensor->scales()->data();
  v.quant_axis = tensor->quant_axis();
  v.layout = tensor->layout();
  if (tensor->data() != nullptr) {
    v.data = tensor->data()->data();
    v.bytes = tensor->data()->size();
  }
  return v;
}

}  // namespace t2mx::model
