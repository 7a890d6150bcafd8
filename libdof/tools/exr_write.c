/* OpenEXRCore writer for doftrace's R, G, B, Z float images. */
#define _POSIX_C_SOURCE 200809L
#include "exr_write.h"

#include <errno.h>
#include <openexr.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct sink { char msg[256]; } sink;

/* OpenEXR reports details through a callback; keep the last one for the
 * message instead of letting the library print.  The callback finds the
 * message's place through this thread's write, not exr_get_user_data:
 * OpenEXRCore calls it with the context's lock held (e.g. for an attribute
 * name it refuses), and asking the context for its user data takes that
 * lock again, which never returns. */
static _Thread_local sink *active_sink;

static void on_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    (void)ctxt;
    (void)code;
    if (active_sink && msg)
        snprintf(active_sink->msg, sizeof active_sink->msg, "%s", msg);
}

static int fail(char *err, size_t n, const char *what, exr_result_t rv,
                const sink *s)
{
    if (s->msg[0])
        snprintf(err, n, "%s: %s", what, s->msg);
    else
        snprintf(err, n, "%s: %s", what, exr_get_default_error_message(rv));
    return -1;
}

/* The image goes to a temporary file next to `path` (".NAME.tmp-XXXXXX",
 * created exclusively), renamed over `path` when complete and removed on
 * any failure.  (OpenEXR's own EXR_INTERMEDIATE_TEMP_FILE leaves its
 * temporary file behind when the rename fails, e.g. when `path` is a
 * directory.) */
static char *temp_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t dn = slash ? (size_t)(slash - path) + 1 : 0, n = strlen(path) + 16;
    char *t = malloc(n);
    if (t)
        snprintf(t, n, "%.*s.%s.tmp-XXXXXX", (int)dn, path, path + dn);
    return t;
}

static int write_file(const char *path, int width, int height, const exr_plane *planes,
                      int n_planes, const exr_meta *meta, size_t n_meta, char *err,
                      size_t errlen);

int exr_write_planes(const char *path, int width, int height, const exr_plane *planes,
                     int n_planes, const exr_meta *meta, size_t n_meta, char *err,
                     size_t errlen)
{
    char *tmp = temp_name(path);
    int fd, rc;
    mode_t um;
    if (!tmp) {
        snprintf(err, errlen, "cannot create the EXR file: out of memory");
        return -1;
    }
    fd = mkstemp(tmp);
    if (fd < 0) {
        snprintf(err, errlen, "cannot create the EXR file (a temporary file in its "
                 "directory): %s", strerror(errno));
        free(tmp);
        return -1;
    }
    /* mkstemp makes the file 0600; give it the permissions a new file gets */
    um = umask(0);
    umask(um);
    if (fchmod(fd, 0666 & ~um) != 0) {
        /* not fatal: the image is still right */
    }
    close(fd);
    rc = write_file(tmp, width, height, planes, n_planes, meta, n_meta, err, errlen);
    active_sink = NULL;
    if (rc == 0 && rename(tmp, path) != 0) {
        snprintf(err, errlen, "cannot put the EXR file in place: %s", strerror(errno));
        rc = -1;
    }
    if (rc != 0)
        unlink(tmp);
    free(tmp);
    return rc;
}

static int write_file(const char *path, int width, int height, const exr_plane *planes,
                      int n_planes, const exr_meta *meta, size_t n_meta, char *err,
                      size_t errlen)
{
    exr_context_t ctx = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_encode_pipeline_t enc;
    exr_chunk_info_t chunk;
    exr_result_t rv;
    int part = 0, lines = 0, y, c, first = 1;
    size_t i;

    sink s;
    memset(&enc, 0, sizeof enc);
    s.msg[0] = 0;
    active_sink = &s;   /* exr_write_planes clears it when this returns */
    init.error_handler_fn = on_error;
    rv = exr_start_write(&ctx, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv != EXR_ERR_SUCCESS)
        return fail(err, errlen, "cannot create the EXR file", rv, &s);
    rv = exr_add_part(ctx, "rgbz", EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(ctx, part, width, height,
                                                 EXR_COMPRESSION_ZIP);
    /* deflate's fastest level: the floats compress almost as well, and at
     * the default level compression took longer than a small render */
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_set_zip_compression_level(ctx, part, 1);
    for (c = 0; c < n_planes && rv == EXR_ERR_SUCCESS; c++) {
        const char *nm = planes[c].name;
        int colour = !strcmp(nm, "R") || !strcmp(nm, "G") || !strcmp(nm, "B");
        rv = exr_add_channel(ctx, part, nm, EXR_PIXEL_FLOAT,
                             colour ? EXR_PERCEPTUALLY_LOGARITHMIC : EXR_PERCEPTUALLY_LINEAR,
                             1, 1);
    }
    for (i = 0; i < n_meta && rv == EXR_ERR_SUCCESS; i++)
        rv = meta[i].is_string
                 ? exr_attr_set_string(ctx, part, meta[i].name, meta[i].text)
                 : exr_attr_set_double(ctx, part, meta[i].name, meta[i].number);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_write_header(ctx);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_scanlines_per_chunk(ctx, part, &lines);
    if (rv != EXR_ERR_SUCCESS) {
        /* the message first: closing may report errors of its own */
        int rc = fail(err, errlen, "cannot write the EXR header", rv, &s);
        exr_finish(&ctx);   /* the caller removes the temporary file */
        return rc;
    }
    for (y = 0; y < height && rv == EXR_ERR_SUCCESS; y += lines) {
        rv = exr_write_scanline_chunk_info(ctx, part, y, &chunk);
        if (rv != EXR_ERR_SUCCESS)
            break;
        rv = first ? exr_encoding_initialize(ctx, part, &chunk, &enc)
                   : exr_encoding_update(ctx, part, &chunk, &enc);
        if (rv != EXR_ERR_SUCCESS)
            break;
        for (c = 0; c < enc.channel_count; c++) {
            exr_coding_channel_info_t *ch = &enc.channels[c];
            int k;
            for (k = 0; k < n_planes && strcmp(ch->channel_name, planes[k].name) != 0; k++)
                ;
            if (k == n_planes) {
                rv = EXR_ERR_INVALID_ARGUMENT;
                break;
            }
            ch->user_pixel_stride = planes[k].stride * (int32_t)sizeof(float);
            ch->user_line_stride = planes[k].stride * (int32_t)sizeof(float) * width;
            ch->user_bytes_per_element = (int16_t)sizeof(float);
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->encode_from_ptr = (const uint8_t *)(planes[k].base +
                                                    (size_t)planes[k].stride *
                                                        (size_t)chunk.start_y * (size_t)width);
        }
        if (rv == EXR_ERR_SUCCESS && first)
            rv = exr_encoding_choose_default_routines(ctx, part, &enc);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_encoding_run(ctx, part, &enc);
        first = 0;
    }
    if (!first)
        exr_encoding_destroy(ctx, &enc);
    if (rv != EXR_ERR_SUCCESS) {
        /* the message first; the caller removes the unfinished temporary file */
        int rc = fail(err, errlen, "cannot write the EXR pixels", rv, &s);
        exr_finish(&ctx);
        return rc;
    }
    rv = exr_finish(&ctx);
    if (rv != EXR_ERR_SUCCESS)
        return fail(err, errlen, "cannot finish the EXR file", rv, &s);
    return 0;
}
