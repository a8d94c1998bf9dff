/* rbs/hash.h — SHA-256 of input files (OpenSSL libcrypto EVP), for results provenance and the cache. */
#ifndef RBS_HASH_H
#define RBS_HASH_H

#include <stddef.h>
#include "rbs/error.h"

/* Hex SHA-256 (64 characters + NUL) of a file's bytes (at most RBS_FILE_INPUT_MAX; a folder or an unreadable
 * file is RBS_EIO naming the path). */
int rbs_hash_file(const char *path, char hex[65], rbs_error *err);

/* Hex SHA-256 of a memory buffer. */
int rbs_hash_buffer(const void *buf, size_t len, char hex[65], rbs_error *err);

#endif
