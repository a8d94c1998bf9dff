/* hash.c — SHA-256 with OpenSSL's EVP interface (no home-made digest). */
#include "rbs/hash.h"

#include <errno.h>
#include <openssl/evp.h>
#include <stdio.h>
#include <string.h>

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
    FILE *f = fopen(path, "rb");
    if (!f)
        return rbs_error_set(err, RBS_EIO, "%s: cannot open: %s", path, strerror(errno));
    EVP_MD_CTX *c = EVP_MD_CTX_new();
    int st = RBS_OK;
    if (!c || !EVP_DigestInit_ex(c, EVP_sha256(), NULL))
        st = rbs_error_set(err, RBS_ELIB, "SHA-256 init failed (OpenSSL)");
    unsigned char buf[65536];
    while (st == RBS_OK) {
        size_t got = fread(buf, 1, sizeof buf, f);
        if (got && !EVP_DigestUpdate(c, buf, got))
            st = rbs_error_set(err, RBS_ELIB, "SHA-256 update failed (OpenSSL)");
        if (got < sizeof buf) {
            if (ferror(f))
                st = rbs_error_set(err, RBS_EIO, "%s: read error", path);
            break;
        }
    }
    unsigned char d[EVP_MAX_MD_SIZE];
    unsigned n = 0;
    if (st == RBS_OK && !EVP_DigestFinal_ex(c, d, &n))
        st = rbs_error_set(err, RBS_ELIB, "SHA-256 final failed (OpenSSL)");
    EVP_MD_CTX_free(c);
    fclose(f);
    if (st == RBS_OK)
        to_hex(d, n, hex);
    return st;
}
