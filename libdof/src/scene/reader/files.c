/* The reader's files: paths compared as the same file, the list of the
 * files a scene opened (for messages), a whole file read with the size
 * limit, and an errno's text. */
#include "reader.h"

/* Length of the directory part of a path, with its final '/'. */
size_t dir_len(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? (size_t)(s - path) + 1 : 0;
}

/* The next path component, skipping separators and "." components. */
static const char *path_comp(const char *p, size_t *n)
{
    for (;;) {
        size_t k = 0;
        while (*p == '/')
            p++;
        if (!*p)
            return NULL;
        while (p[k] && p[k] != '/')
            k++;
        if (k == 1 && p[0] == '.') {
            p++;
            continue;
        }
        *n = k;
        return p;
    }
}

/* Lexically the same path ("a/./b" = "a//b" = "a/b"; ".." is not resolved:
 * a recursion it hides is still caught by DOF_MAX_INCLUDE_DEPTH). */
int same_path(const char *a, const char *b)
{
    if ((a[0] == '/') != (b[0] == '/'))
        return 0;
    for (;;) {
        size_t na = 0, nb = 0;
        const char *ca = path_comp(a, &na), *cb = path_comp(b, &nb);
        if (!ca || !cb)
            return ca == cb;
        if (na != nb || memcmp(ca, cb, na) != 0)
            return 0;
        a = ca + na;
        b = cb + nb;
    }
}

/* Index of a file in the list, adding it if new. */
int file_add(parser *P, const char *path)
{
    size_t i;
    for (i = 0; i < P->nfiles; i++)
        if (same_path(P->files[i], path))
            return (int)i;
    if (P->nfiles >= (size_t)INT32_MAX)
        oom(P);
    P->files = grow(P, P->files, &P->capfiles, P->nfiles + 1, sizeof *P->files, SIZE_MAX);
    P->files[P->nfiles] = xstrndup(P, path, strlen(path));
    return (int)P->nfiles++;
}

/* Reads a whole file, refusing one larger than DOF_MAX_SCENE_BYTES before
 * reading it (by its size where the stream can seek, else as it is read). */
int read_whole(const char *path, char **out, size_t *outlen, int *eno)
{
    const size_t limit = (size_t)DOF_MAX_SCENE_BYTES;
    FILE *f;
    char *buf;
    size_t cap, len = 0;
    long sz = -1;
    *out = NULL;
    *outlen = 0;
    *eno = 0;
    errno = 0;
    f = fopen(path, "rb");
    if (!f) {
        *eno = errno;
        return RD_OPEN;
    }
    /* a directory opens but does not read: say so, not "too large" */
    if (getc(f) == EOF && ferror(f)) {
        *eno = errno;
        fclose(f);
        return RD_READ;
    }
    rewind(f);
    if (fseek(f, 0, SEEK_END) == 0) {
        sz = ftell(f);
        if (sz > DOF_MAX_SCENE_BYTES) {
            fclose(f);
            return RD_BIG;
        }
    }
    rewind(f);
    cap = sz >= 0 ? (size_t)sz + 1 : 65536;
    buf = malloc(cap);
    if (!buf) {
        fclose(f);
        return RD_NOMEM;
    }
    for (;;) {
        size_t got;
        if (len == cap) {
            size_t nc = cap > limit / 2 ? limit + 1 : cap * 2;
            char *nb;
            if (nc <= cap) {         /* already holds limit + 1 bytes */
                free(buf);
                fclose(f);
                return RD_BIG;
            }
            nb = realloc(buf, nc);
            if (!nb) {
                free(buf);
                fclose(f);
                return RD_NOMEM;
            }
            buf = nb;
            cap = nc;
        }
        errno = 0;
        got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (len > limit) {
            free(buf);
            fclose(f);
            return RD_BIG;
        }
        if (got == 0) {
            if (ferror(f)) {
                *eno = errno;
                free(buf);
                fclose(f);
                return RD_READ;
            }
            break;
        }
    }
    fclose(f);
    *out = buf;
    *outlen = len;
    return RD_OK;
}

const char *errno_text(int eno)
{
    return eno ? strerror(eno) : "unknown error";
}
