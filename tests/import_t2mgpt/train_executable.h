// The path of the t2mx-train binary the subcommand tests run.
#pragma once

namespace t2mx::import_t2mgpt {
const char* train_executable();
}  // namespace t2mx::import_t2mgpt
