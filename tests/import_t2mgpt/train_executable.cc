// Where the t2mx-train binary under test was built (a compile definition of this file only).
#include "tests/import_t2mgpt/train_executable.h"

namespace t2mx::import_t2mgpt {
const char* train_executable() {
  return T2MX_TRAIN_EXE;
}
}  // namespace t2mx::import_t2mgpt
