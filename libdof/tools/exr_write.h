/* Writing float32 linear OpenEXR through OpenEXRCore (the C API). */
#ifndef DOF_EXR_WRITE_H
#define DOF_EXR_WRITE_H

#include <stddef.h>

typedef struct exr_meta {
    const char *name;
    int is_string;
    double number;            /* stored as an EXR double attribute */
    const char *text;
} exr_meta;

/* One float32 channel: pixel (x, y) is base[(y * width + x) * stride]. */
typedef struct exr_plane {
    const char *name;
    const float *base;
    int stride;               /* floats between neighbouring pixels */
} exr_plane;

/* Writes a width x height image with the given float32 channels,
 * ZIP-compressed, plus the given header attributes.  The file appears only
 * when complete (OpenEXR writes a temporary file and renames it).  Returns
 * 0, or -1 with a sentence in err. */
int exr_write_planes(const char *path, int width, int height, const exr_plane *planes,
                     int n_planes, const exr_meta *meta, size_t n_meta, char *err,
                     size_t errlen);

#endif
