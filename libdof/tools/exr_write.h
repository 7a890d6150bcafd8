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

/* Writes a width x height image with channels R, G, B, Z (float32) from
 * `rgbz` (4 floats per pixel, row-major), ZIP-compressed, plus the given
 * header attributes.  The file appears only when complete (OpenEXR writes a
 * temporary file and renames it).  Returns 0, or -1 with a sentence in err. */
int exr_write_rgbz(const char *path, int width, int height, const float *rgbz,
                   const exr_meta *meta, size_t n_meta, char *err, size_t errlen);

#endif
