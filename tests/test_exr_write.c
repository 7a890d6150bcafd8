/* exr_write_planes (the tools' OpenEXR writer): a good image is written;
 * an attribute OpenEXRCore refuses (a name longer than 31 bytes) gives
 * -1 with OpenEXR's own message and leaves no file behind, and returns
 * (OpenEXRCore reports it with the context's lock held: a handler that
 * takes the lock again never returns; make check runs this under a
 * timeout). */
#define _POSIX_C_SOURCE 200809L
#include "../libdof/tools/exr_write.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int failed;

#define EXPECT(cond, ...)                                                   \
    do {                                                                    \
        if (!(cond)) {                                                      \
            fprintf(stderr, "test_exr_write: FAIL: " __VA_ARGS__);          \
            fprintf(stderr, "\n");                                          \
            failed = 1;                                                     \
        }                                                                   \
    } while (0)

/* files in dir, "." and ".." aside */
static int entries(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d)
        return -1;
    while ((e = readdir(d)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

int main(void)
{
    char dir[] = "/tmp/test_exr_write.XXXXXX", path[64], err[512];
    float px[4 * 3 * 2];
    exr_plane planes[1];
    exr_meta meta[2];
    struct stat st;
    int i, rc;
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    snprintf(path, sizeof path, "%s/out.exr", dir);
    for (i = 0; i < 4 * 3 * 2; i++)
        px[i] = (float)i / 7;
    planes[0].name = "R";
    planes[0].base = px;
    planes[0].stride = 1;
    meta[0].name = "libdofTestNumber";
    meta[0].is_string = 0;
    meta[0].number = 0.25;
    meta[0].text = NULL;
    meta[1] = meta[0];
    meta[1].name = "libdofAnAttributeNameOfFortyBytesLong!!!";
    rc = exr_write_planes(path, 4, 3, planes, 1, meta, 1, err, sizeof err);
    EXPECT(rc == 0 && stat(path, &st) == 0 && st.st_size > 0, "a good image: rc %d (%s)", rc,
           rc ? err : "");
    EXPECT(entries(dir) == 1, "a good image: %d files in the directory, not 1", entries(dir));
    unlink(path);
    err[0] = 0;
    rc = exr_write_planes(path, 4, 3, planes, 1, meta, 2, err, sizeof err);
    printf("test_exr_write: a 40-byte attribute name: rc %d, \"%s\"\n", rc, err);
    EXPECT(rc == -1, "a refused attribute: rc %d", rc);
    /* OpenEXR's own words, naming the attribute, not a default message */
    EXPECT(strstr(err, "cannot write the EXR header: ") == err && strstr(err, meta[1].name) != NULL,
           "a refused attribute: message \"%s\"", err);
    EXPECT(entries(dir) == 0, "a refused attribute: %d files left behind", entries(dir));
    rmdir(dir);
    if (failed)
        return 1;
    printf("test_exr_write: all passed\n");
    return 0;
}
