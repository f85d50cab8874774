// The release string, from CMake (T2MX_VERSION_STRING, set on the t2mx_model target).
#include "runtime/model/model_version.h"

namespace t2mx::model {

const char* t2mx_version_string() {
  return T2MX_VERSION_STRING;
}

}  // namespace t2mx::model
