/* hash.c — SHA-256 with OpenSSL's EVP interface (no home-made digest); files are read whole with
 * rbs_file_read (size limit RBS_FILE_INPUT_MAX, clear errors for folders and read failures). */
#include "rbs/hash.h"

#include <openssl/evp.h>
#include <stdlib.h>

#include "rbs/file.h"

static void to_hex(const unsigned char *d, unsigned n, char hex[65])
{
    static const char *x = "0123456789abcdef";
    for (unsigned i = 0; i < n && i < 32; i++) {
        hex[2 * i] = x[d[i] >> 4];
        hex[2 * i + 1] = x[d[i] & 15];
    }
    hex[64] = '\0';
}

int rbs_hash_buffer(const void *buf, size_t len, char hex[65], rbs_error *err)
{
    unsigned char d[EVP_MAX_MD_SIZE];
    unsigned n = 0;
    if (!EVP_Digest(buf, len, d, &n, EVP_sha256(), NULL))
        return rbs_error_set(err, RBS_ELIB, "SHA-256 failed (OpenSSL)");
    to_hex(d, n, hex);
    return RBS_OK;
}

int rbs_hash_file(const char *path, char hex[65], rbs_error *err)
{
    char *data = NULL;
    size_t len = 0;
    int st = rbs_file_read(path, RBS_FILE_INPUT_MAX, &data, &len, err);
    if (st == RBS_OK)
        st = rbs_hash_buffer(data, len, hex, err);
    free(data);
    return st;
}
