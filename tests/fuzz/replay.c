/*
 * replay.c - runs a libFuzzer target's LLVMFuzzerTestOneInput on files,
 * without libFuzzer: for regression inputs in `make check`, under gcc, the
 * sanitizers or valgrind.  Link it with exactly one target
 * (tests/fuzz/fuzz_scene.c or tests/fuzz/fuzz_camera.c).
 *
 *   replay FILE|DIR...     every file given, and every regular file in
 *                          each directory given (not recursive, sorted)
 *
 * A target that breaks an invariant aborts, so the first bad input stops
 * the run (its name is printed first).  Prints "replay: N inputs" and
 * exits 0 when every input ran; 2 when a file or directory cannot be read.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int verbose;
static const char *current = "";

/* Names the input that crashed the target or broke an invariant. */
static void on_signal(int sig)
{
    static const char a[] = "replay: the input that failed: ";
    ssize_t r;
    r = write(2, a, sizeof a - 1);
    r = write(2, current, strlen(current));
    r = write(2, "\n", 1);
    (void)r;
    signal(sig, SIG_DFL);
    raise(sig);
}

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    unsigned char *buf = NULL;
    size_t len = 0, cap = 0;
    if (!f) {
        fprintf(stderr, "replay: %s: %s\n", path, strerror(errno));
        return -1;
    }
    for (;;) {
        size_t got;
        if (len == cap) {
            size_t nc = cap ? 2 * cap : 65536;
            unsigned char *nb = realloc(buf, nc);
            if (!nb) {
                fprintf(stderr, "replay: %s: out of memory\n", path);
                free(buf);
                fclose(f);
                return -1;
            }
            buf = nb;
            cap = nc;
        }
        got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        fprintf(stderr, "replay: %s: read error\n", path);
        free(buf);
        fclose(f);
        return -1;
    }
    fclose(f);
    if (verbose)
        fprintf(stderr, "replay: %s (%zu bytes)\n", path, len);
    current = path;
    /* libFuzzer hands the target an exactly sized buffer: so does this (a
     * copy of its own size lets ASan see a read one past the end). */
    {
        unsigned char *exact = malloc(len ? len : 1);
        if (!exact) {
            free(buf);
            return -1;
        }
        memcpy(exact, buf, len);
        free(buf);
        LLVMFuzzerTestOneInput(exact, len);
        free(exact);
    }
    return 0;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int run_dir(const char *dir, size_t *count)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char **names = NULL;
    size_t n = 0, cap = 0, i;
    int rc = 0;
    if (!d) {
        fprintf(stderr, "replay: %s: %s\n", dir, strerror(errno));
        return -1;
    }
    while ((e = readdir(d)) != NULL) {
        size_t l;
        char *p;
        struct stat st;
        if (e->d_name[0] == '.')
            continue;
        l = strlen(dir) + strlen(e->d_name) + 2;
        p = malloc(l);
        if (!p)
            break;
        snprintf(p, l, "%s/%s", dir, e->d_name);
        if (stat(p, &st) != 0 || !S_ISREG(st.st_mode)) {
            free(p);
            continue;
        }
        if (n == cap) {
            char **nn = realloc(names, (cap ? 2 * cap : 64) * sizeof *names);
            if (!nn) {
                free(p);
                break;
            }
            names = nn;
            cap = cap ? 2 * cap : 64;
        }
        names[n++] = p;
    }
    closedir(d);
    if (n)
        qsort(names, n, sizeof *names, cmp_str);
    for (i = 0; i < n; i++) {
        if (run_file(names[i]) != 0)
            rc = -1;
        else
            (*count)++;
        free(names[i]);
    }
    free(names);
    return rc;
}

int main(int argc, char **argv)
{
    size_t count = 0;
    int i, rc = 0;
    /* only SIGABRT (the targets' invariants): a sanitizer keeps its own
     * SIGSEGV report; -v names every input before it runs */
    signal(SIGABRT, on_signal);
    if (argc < 2) {
        fprintf(stderr, "usage: %s [-v] FILE|DIR...\n", argv[0]);
        return 2;
    }
    for (i = 1; i < argc; i++) {
        struct stat st;
        if (!strcmp(argv[i], "-v")) {
            verbose = 1;
            continue;
        }
        if (stat(argv[i], &st) != 0) {
            fprintf(stderr, "replay: %s: %s\n", argv[i], strerror(errno));
            rc = 2;
            continue;
        }
        if (S_ISDIR(st.st_mode)) {
            if (run_dir(argv[i], &count) != 0)
                rc = 2;
        } else if (run_file(argv[i]) != 0) {
            rc = 2;
        } else {
            count++;
        }
    }
    printf("replay: %zu inputs\n", count);
    return rc;
}
