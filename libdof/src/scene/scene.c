/* Scenes: freeing, symbol look-up, the declared camera and error lines.
 * The reader itself is in scene_read.c. */
#include "dof.h"
#include "../camera/camera_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

void dof_scene_drop_accel(dof_scene *scene)
{
    dof__accel_free(scene);
}

dof_status dof_scene_build_accel(dof_scene *scene)
{
    return scene ? dof__accel_build(scene) : DOF_ERR_NULL;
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

dof_status dof_scene_make_camera(const dof_scene *scene, int width, int height,
                                 dof_camera *cam)
{
    dof_camera_desc desc;
    if (!scene || !cam)
        return DOF_ERR_NULL;
    if (!scene->camera.present)
        return DOF_ERR_SCENE;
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
