/* Fixtures for the C API test: a valid tiny model and a bad file, written with the project's
 * own writer (C++), callable from C. */
#ifndef T2MX_TESTS_CAPI_CAPI_FIXTURE_H_
#define T2MX_TESTS_CAPI_CAPI_FIXTURE_H_

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Writes both files in the temporary folder; their paths go to `good` and `bad` (each
 * `capacity` bytes). Returns 0 on success. */
int t2mx_test_write_fixtures(char* good, char* bad, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif
