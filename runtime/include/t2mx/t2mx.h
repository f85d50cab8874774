/* t2mx.h: the C API of libt2mx, text to expressive whole-body motion on the device.
 *
 * Plain C (C99 and C++), no C++ types, and no exception ever crosses it. Every function that
 * can fail returns a t2mx_status_code and, when `error` is not NULL, fills it with the code and
 * a message naming the field or argument at fault.
 *
 * Ownership: a t2mx_model is created by t2mx_model_open / t2mx_model_open_bytes and must be
 * released with t2mx_model_close. Strings returned by getters belong to the model and stay
 * valid until it is closed. A model may be read from several threads at once.
 */
#ifndef T2MX_T2MX_H_
#define T2MX_T2MX_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The library's version, e.g. "0.1.0". Static storage. */
const char* t2mx_version(void);

/* The .t2mx schema version this library reads (files of the same major, any minor). */
uint32_t t2mx_schema_major(void);
uint32_t t2mx_schema_minor(void);

/* Mirrors t2mx::StatusCode (runtime/core/status.h); the tens digit says who is at fault. */
typedef enum t2mx_status_code {
  T2MX_OK = 0,
  /* The caller: a bad argument or a call out of order. */
  T2MX_INVALID_ARGUMENT = 10,
  T2MX_FAILED_PRECONDITION = 11,
  T2MX_OUT_OF_RANGE = 12,
  /* The system: files and the OS. */
  T2MX_NOT_FOUND = 20,
  T2MX_IO_ERROR = 21,
  /* Resources: memory and arenas. */
  T2MX_OUT_OF_MEMORY = 30,
  T2MX_ARENA_EXHAUSTED = 31,
  /* The content of a file (model, rig, dataset, motion). */
  T2MX_INVALID_FILE = 40,
  T2MX_UNSUPPORTED_VERSION = 41,
  /* A bug in t2mx itself. */
  T2MX_INTERNAL = 50
} t2mx_status_code;

/* Short stable name of a code ("invalid_file"); "unknown" for other values. Static storage. */
const char* t2mx_status_code_name(t2mx_status_code code);

#define T2MX_ERROR_MESSAGE_CAPACITY 256

/* Filled by failing calls: the code and a NUL-terminated message (possibly truncated). */
typedef struct t2mx_error {
  t2mx_status_code code;
  char message[T2MX_ERROR_MESSAGE_CAPACITY];
} t2mx_error;

/* A loaded, verified model (opaque). */
typedef struct t2mx_model t2mx_model;

/* Maps the file at `path` read-only and verifies it; on success *model is the new model and
 * the mapping lives until t2mx_model_close. On failure *model is set to NULL. Errors:
 * T2MX_INVALID_ARGUMENT (NULL arguments), T2MX_NOT_FOUND / T2MX_IO_ERROR, T2MX_INVALID_FILE
 * (message names the field), T2MX_UNSUPPORTED_VERSION, T2MX_OUT_OF_MEMORY. */
t2mx_status_code t2mx_model_open(const char* path, t2mx_model** model, t2mx_error* error);

/* Verifies `size` bytes at `data`, which the model BORROWS: they must stay valid and unchanged
 * until t2mx_model_close. `data` must be 64-byte aligned (weights are used in place);
 * otherwise T2MX_INVALID_ARGUMENT. Other errors as t2mx_model_open. */
t2mx_status_code t2mx_model_open_bytes(const void* data, size_t size, t2mx_model** model,
                                       t2mx_error* error);

/* Releases the model (and its mapping, if it owns one). NULL is allowed. */
void t2mx_model_close(t2mx_model* model);

/* Output frames per second (30 for T2M-X models). 0 for a NULL model. */
uint32_t t2mx_model_fps(const t2mx_model* model);
/* Frames per motion token (4). 0 for a NULL model. */
uint32_t t2mx_model_downsampling(const t2mx_model* model);
/* Longest motion, in tokens. 0 for a NULL model. */
uint32_t t2mx_model_max_tokens(const t2mx_model* model);

/* Modalities, in file order: their count, and for index < count their name ("body", "hand",
 * "face") and feature size (260, 180, 56). Out of range or NULL: NULL / 0. */
uint32_t t2mx_model_num_modalities(const t2mx_model* model);
const char* t2mx_model_modality_name(const t2mx_model* model, uint32_t index);
uint32_t t2mx_model_modality_feature_dim(const t2mx_model* model, uint32_t index);

/* GPT branches, in file order: their count, and for index < count their name and the name of
 * the modality they predict. Out of range or NULL: NULL. */
uint32_t t2mx_model_num_branches(const t2mx_model* model);
const char* t2mx_model_branch_name(const t2mx_model* model, uint32_t index);
const char* t2mx_model_branch_modality(const t2mx_model* model, uint32_t index);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* T2MX_T2MX_H_ */
