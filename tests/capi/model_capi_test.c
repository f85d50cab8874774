/* The C API, compiled as C: open a model from a file and from bytes, read its info, get
 * clear error codes for bad input, and generate a motion through a session on a rig (the
 * header and the whole path work from C). The fixture is written first by the test's C++
 * helper (capi_fixture.cc) with the project's own writer. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/include/t2mx/t2mx.h"
#include "tests/capi/capi_fixture.h"

static int failures = 0;
#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

static void opens_a_file_and_reads_its_info(const char* path) {
  t2mx_model* model = NULL;
  t2mx_error error;
  CHECK(t2mx_model_open(path, &model, &error) == T2MX_OK);
  CHECK(model != NULL);
  CHECK(error.code == T2MX_OK);
  CHECK(t2mx_model_fps(model) == 30);
  CHECK(t2mx_model_downsampling(model) == 4);
  CHECK(t2mx_model_max_tokens(model) == 128);
  CHECK(t2mx_model_num_modalities(model) == 3);
  CHECK(strcmp(t2mx_model_modality_name(model, 0), "body") == 0);
  CHECK(t2mx_model_modality_feature_dim(model, 0) == 260);
  CHECK(t2mx_model_modality_feature_dim(model, 1) == 180);
  CHECK(t2mx_model_modality_feature_dim(model, 2) == 56);
  CHECK(t2mx_model_modality_name(model, 3) == NULL);
  CHECK(t2mx_model_num_branches(model) == 3);
  CHECK(strcmp(t2mx_model_branch_name(model, 1), "hand") == 0);
  CHECK(strcmp(t2mx_model_branch_modality(model, 2), "face") == 0);
  CHECK(t2mx_model_branch_name(model, 3) == NULL);
  CHECK(t2mx_model_close(model, &error) == T2MX_OK);
}

static void opens_aligned_bytes_and_rejects_misaligned_ones(const char* path) {
  FILE* f = fopen(path, "rb");
  CHECK(f != NULL);
  if (f == NULL) return;
  fseek(f, 0, SEEK_END);
  const size_t size = (size_t)ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char* buffer = (unsigned char*)aligned_alloc(64, ((size + 64) / 64 + 1) * 64);
  CHECK(fread(buffer, 1, size, f) == size);
  fclose(f);

  t2mx_model* model = NULL;
  t2mx_error error;
  CHECK(t2mx_model_open_bytes(buffer, size, &model, &error) == T2MX_OK);
  CHECK(t2mx_model_num_branches(model) == 3);
  CHECK(t2mx_model_close(model, NULL) == T2MX_OK);

  memmove(buffer + 1, buffer, size);
  CHECK(t2mx_model_open_bytes(buffer + 1, size, &model, &error) == T2MX_INVALID_ARGUMENT);
  CHECK(model == NULL);
  CHECK(strstr(error.message, "not 64-byte aligned") != NULL);
  free(buffer);
}

static void reports_bad_files_and_arguments(const char* bad_path) {
  t2mx_model* model = (t2mx_model*)&failures; /* must be reset to NULL on failure */
  t2mx_error error;
  CHECK(t2mx_model_open(bad_path, &model, &error) == T2MX_INVALID_FILE);
  CHECK(model == NULL);
  CHECK(error.code == T2MX_INVALID_FILE);
  CHECK(strstr(error.message, "file identifier") != NULL);
  CHECK(strcmp(t2mx_status_code_name(error.code), "invalid_file") == 0);

  CHECK(t2mx_model_open("/nonexistent/model.t2mx", &model, &error) == T2MX_NOT_FOUND);
  CHECK(t2mx_model_open(NULL, &model, &error) == T2MX_INVALID_ARGUMENT);
  CHECK(strstr(error.message, "path") != NULL);
  CHECK(t2mx_model_open(bad_path, NULL, NULL) == T2MX_INVALID_ARGUMENT);
  /* NULL error pointer and NULL model handle are allowed. */
  CHECK(t2mx_model_open(bad_path, &model, NULL) == T2MX_INVALID_FILE);
  CHECK(t2mx_model_fps(NULL) == 0);
  CHECK(t2mx_model_num_branches(NULL) == 0);
  CHECK(t2mx_model_close(NULL, &error) == T2MX_OK);
}

static void generates_a_motion_on_a_rig(const char* path) {
  t2mx_model* model = NULL;
  t2mx_rig* rig = NULL;
  t2mx_session* session = NULL;
  t2mx_error error;
  CHECK(t2mx_model_open(path, &model, &error) == T2MX_OK);
  CHECK(t2mx_rig_open(T2MX_STANDIN_RIG, &rig, &error) == T2MX_OK);
  if (model == NULL || rig == NULL) return;

  t2mx_session_config config;
  memset(&config, 0, sizeof config);
  config.rig = rig;
  CHECK(t2mx_session_create(model, &config, NULL, 0, &session, &error) == T2MX_OK);
  if (session == NULL) return;
  t2mx_generation_options options;
  t2mx_generation_options_init(&options);
  options.seed = 7;
  options.min_tokens = 4;
  options.max_tokens = 10;
  CHECK(t2mx_session_begin(session, "a person waves", &options, &error) == T2MX_OK);

  t2mx_frame frames[64];
  uint32_t total = 0;
  int ended = 0;
  while (!ended && total < 1000) {
    t2mx_step_info info;
    CHECK(t2mx_session_step(session, &info, &error) == T2MX_OK);
    if (error.code != T2MX_OK) break;
    ended = info.motion_ended;
    total += t2mx_session_take_frames(session, frames, 64);
  }
  CHECK(ended);
  CHECK(total >= 4 * 4 && total <= 4 * 10);
  t2mx_joints joints;
  CHECK(t2mx_session_pose(session, &frames[0], &joints, NULL, 0, &error) == T2MX_OK);
  CHECK(isfinite(joints.world_positions[15][1]) && isfinite(joints.world_rotations[54][8]));

  /* Nothing closes while the session uses it. */
  CHECK(t2mx_model_close(model, &error) == T2MX_FAILED_PRECONDITION);
  CHECK(strstr(error.message, "session") != NULL);
  CHECK(t2mx_rig_close(rig, &error) == T2MX_FAILED_PRECONDITION);
  t2mx_session_destroy(session);
  CHECK(t2mx_rig_close(rig, &error) == T2MX_OK);
  CHECK(t2mx_model_close(model, &error) == T2MX_OK);
}

int main(void) {
  char good[512], bad[512];
  if (t2mx_test_write_fixtures(good, bad, sizeof good) != 0) {
    fprintf(stderr, "could not write the fixtures\n");
    return 1;
  }
  CHECK(strcmp(t2mx_version(), "") != 0);
  CHECK(t2mx_schema_major() == 2);
  opens_a_file_and_reads_its_info(good);
  opens_aligned_bytes_and_rejects_misaligned_ones(good);
  reports_bad_files_and_arguments(bad);
  generates_a_motion_on_a_rig(good);
  remove(good);
  remove(bad);
  if (failures)
    fprintf(stderr, "%d checks failed\n", failures);
  else
    printf("model C API: all checks passed\n");
  return failures ? 1 : 0;
}
