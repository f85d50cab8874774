// Writes the C API test's fixtures with the project's own model writer.
#include "tests/capi/capi_fixture.h"

#include <unistd.h>

#include <cstdio>
#include <string>

#include "converter/model_writer/example_model.h"
#include "converter/model_writer/model_serializer.h"
#include "tests/support/scratch_files.h"

extern "C" int t2mx_test_write_fixtures(char* good, char* bad, size_t capacity) {
  const std::string good_path = t2mx::test_support::scratch_path("tiny.t2mx");
  const std::string bad_path = t2mx::test_support::scratch_path("bad.t2mx");
  auto model = t2mx::converter::make_example_model(t2mx::converter::example_config("tiny"), 9);
  if (!t2mx::converter::write_model_file(good_path, *model).is_ok()) return 1;
  std::FILE* f = std::fopen(bad_path.c_str(), "wb");
  if (f == nullptr) return 1;
  std::fputs("NOPE, this is not a model", f);
  std::fclose(f);
  std::snprintf(good, capacity, "%s", good_path.c_str());
  std::snprintf(bad, capacity, "%s", bad_path.c_str());
  return 0;
}
