/* Scenes: loading (the reader, then the bounding-volume hierarchy), freeing,
 * what a loaded scene holds, its camera and error lines. */
#include "scene_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Reads the file `name` (from_file) or `text` into a new scene and builds
 * its hierarchy. */
static dof_status load(const char *name, const char *text, size_t len, int from_file,
                       const dof_scene_options *opt, dof_scene **out, dof_error *err)
{
    dof_error local;
    dof_scene *sc;
    dof_status st;
    if (!err)
        err = &local;
    memset(err, 0, sizeof *err);
    if (out)
        *out = NULL;
    if (!out || !name || (!from_file && !text && len > 0)) {
        err->status = DOF_ERR_NULL;
        snprintf(err->message, sizeof err->message, "%s", dof_status_string(DOF_ERR_NULL));
        return DOF_ERR_NULL;
    }
    sc = calloc(1, sizeof *sc);
    if (!sc) {
        err->status = DOF_ERR_NO_MEMORY;
        snprintf(err->file, sizeof err->file, "%s", name);
        snprintf(err->message, sizeof err->message, "out of memory while reading the scene");
        return DOF_ERR_NO_MEMORY;
    }
    st = dof__read_scene(name, text ? text : "", len, from_file, opt, sc, err);
    if (st != DOF_OK) {
        free(sc);
        return st;
    }
    if (dof__accel_build(sc) != DOF_OK) {
        dof_scene_free(sc);
        err->status = DOF_ERR_NO_MEMORY;
        snprintf(err->file, sizeof err->file, "%s", name);
        snprintf(err->message, sizeof err->message,
                 "out of memory while building the scene's bounding-volume hierarchy");
        return DOF_ERR_NO_MEMORY;
    }
    err->status = DOF_OK;
    *out = sc;
    return DOF_OK;
}

dof_status dof_scene_load(const char *path, const dof_scene_options *opt,
                          dof_scene **out, dof_error *err)
{
    return load(path, NULL, 0, 1, opt, out, err);
}

dof_status dof_scene_parse(const char *name, const char *text, size_t len,
                           const dof_scene_options *opt, dof_scene **out,
                           dof_error *err)
{
    return load(name ? name : "<string>", text, len, 0, opt, out, err);
}

void dof_scene_free(dof_scene *scene)
{
    size_t i;
    if (!scene)
        return;
    dof__accel_free(scene);
    for (i = 0; i < scene->n_symbols; i++)
        free(scene->symbols[i].name);
    for (i = 0; i < scene->n_files; i++)
        free(scene->files[i]);
    free(scene->symbols);
    free(scene->files);
    free(scene->objects);
    free(scene->lights);
    free(scene);
}

size_t dof_scene_object_count(const dof_scene *scene)
{
    return scene ? scene->n_objects : 0;
}

const dof_object *dof_scene_object(const dof_scene *scene, size_t i)
{
    return scene && i < scene->n_objects ? &scene->objects[i] : NULL;
}

int dof_object_fixed(const dof_object *ob)
{
    return ob && (ob->filter != 0 || ob->transmit != 0 || ob->finish.reflection.r != 0 ||
                  ob->finish.reflection.g != 0 || ob->finish.reflection.b != 0);
}

size_t dof_scene_light_count(const dof_scene *scene)
{
    return scene ? scene->n_lights : 0;
}

const dof_light *dof_scene_light(const dof_scene *scene, size_t i)
{
    return scene && i < scene->n_lights ? &scene->lights[i] : NULL;
}

size_t dof_scene_file_count(const dof_scene *scene)
{
    return scene ? scene->n_files : 0;
}

const char *dof_scene_file(const dof_scene *scene, size_t i)
{
    return scene && i < scene->n_files ? scene->files[i] : NULL;
}

size_t dof_scene_symbol_count(const dof_scene *scene)
{
    return scene ? scene->n_symbols : 0;
}

const dof_symbol *dof_scene_symbol_at(const dof_scene *scene, size_t i)
{
    return scene && i < scene->n_symbols ? &scene->symbols[i] : NULL;
}

const dof_value *dof_scene_symbol(const dof_scene *scene, const char *name)
{
    size_t i;
    if (!scene || !name)
        return NULL;
    for (i = 0; i < scene->n_symbols; i++)
        if (scene->symbols[i].name && strcmp(scene->symbols[i].name, name) == 0)
            return &scene->symbols[i].value;
    return NULL;
}

dof_rgb dof_scene_background(const dof_scene *scene)
{
    dof_rgb zero = {0, 0, 0};
    return scene ? scene->background : zero;
}

dof_rgb dof_scene_ambient_light(const dof_scene *scene)
{
    dof_rgb zero = {0, 0, 0};
    return scene ? scene->ambient_light : zero;
}

double dof_scene_assumed_gamma(const dof_scene *scene)
{
    return scene ? scene->assumed_gamma : 0;
}

int dof_scene_max_trace_level(const dof_scene *scene)
{
    return scene ? scene->max_trace_level : 0;
}

const dof_scene_camera *dof_scene_declared_camera(const dof_scene *scene)
{
    return scene ? &scene->camera : NULL;
}

dof_status dof_scene_make_camera(const dof_scene *scene, int width, int height,
                                 dof_camera *cam)
{
    dof_camera_desc desc;
    if (!scene || !cam)
        return DOF_ERR_NULL;
    if (!scene->camera.present)
        return DOF_ERR_SCENE;
    /* dof_camera_init is a pure function of its description: the reader's
     * camera is the one this would build at that size */
    if (width == scene->built.width && height == scene->built.height) {
        *cam = scene->built;
        return DOF_OK;
    }
    memset(&desc, 0, sizeof desc);
    desc.lens = scene->camera.lens;
    desc.width = width;
    desc.height = height;
    desc.eye = scene->camera.eye;
    desc.look_at = scene->camera.look_at;
    desc.up = scene->camera.up;
    desc.handedness = DOF_LEFT_HANDED;   /* POV-Ray's convention */
    return dof_camera_init(cam, &desc);
}

int dof_scene_default_spp(const dof_scene *scene, const dof_camera *cam)
{
    const dof_lens *lens = cam ? &cam->lens
                         : scene && scene->camera.present ? &scene->camera.lens : NULL;
    if (lens && dof_is_pinhole(lens))
        return 1;
    return scene && scene->camera.samples > 0 ? scene->camera.samples : 1;
}

void dof_scene_drop_accel(dof_scene *scene)
{
    dof__accel_free(scene);
}

dof_status dof_scene_build_accel(dof_scene *scene)
{
    return scene ? dof__accel_build(scene) : DOF_ERR_NULL;
}

int dof_scene_has_accel(const dof_scene *scene)
{
    return scene && scene->accel != NULL;
}

void dof_error_format(const dof_error *err, char *buf, size_t size)
{
    char file[sizeof err->file + 1], msg[sizeof err->message + 1];
    if (!buf || size == 0)
        return;
    if (!err) {
        snprintf(buf, size, "(no error)");
        return;
    }
    /* The fields are fixed arrays that a caller may have filled without a
     * terminator: never read past them. */
    memcpy(file, err->file, sizeof err->file);
    file[sizeof err->file] = '\0';
    memcpy(msg, err->message, sizeof err->message);
    msg[sizeof err->message] = '\0';
    if (err->status == DOF_OK && !msg[0])
        snprintf(buf, size, "%s", dof_status_string(DOF_OK));
    else if (!file[0])
        snprintf(buf, size, "%s", msg[0] ? msg : dof_status_string(err->status));
    else if (err->line <= 0)
        snprintf(buf, size, "%s: %s", file, msg[0] ? msg : dof_status_string(err->status));
    else if (err->column <= 0)
        snprintf(buf, size, "%s:%d: %s", file, err->line,
                 msg[0] ? msg : dof_status_string(err->status));
    else
        snprintf(buf, size, "%s:%d:%d: %s", file, err->line, err->column,
                 msg[0] ? msg : dof_status_string(err->status));
}
