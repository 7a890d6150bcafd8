/* Every invalid input returns its own status; valid ones never give NaN. */
#include "check.h"
#include "dof.h"

#include <math.h>
#include <string.h>

static dof_status lens_st(double f, double n, double fw, double fh, double s,
                          int shape, int blades, double rot, int model, int fit)
{
    dof_lens l, out;
    memset(&l, 0, sizeof l);
    l.focal_length = f;
    l.f_number = n;
    l.film_width = fw;
    l.film_height = fh;
    l.focus_distance = s;
    l.aperture = (dof_aperture_shape)shape;
    l.blades = blades;
    l.rotation = rot;
    l.fov_model = (dof_fov_model)model;
    l.fit = (dof_fit)fit;
    return dof_lens_resolve(&l, &out);
}

static void each_invalid_lens_field_has_its_status(void)
{
    CHECK_INT(lens_st(0.05, 2, 0, 0, 1, 0, 0, 0, 0, 0), DOF_OK);
    CHECK_INT(lens_st(0, 2, 0, 0, 1, 0, 0, 0, 0, 0), DOF_ERR_FOCAL_LENGTH);
    CHECK_INT(lens_st(-0.05, 2, 0, 0, 1, 0, 0, 0, 0, 0), DOF_ERR_FOCAL_LENGTH);
    CHECK_INT(lens_st(NAN, 2, 0, 0, 1, 0, 0, 0, 0, 0), DOF_ERR_FOCAL_LENGTH);
    CHECK_INT(lens_st(INFINITY, 2, 0, 0, 1, 0, 0, 0, 0, 0), DOF_ERR_FOCAL_LENGTH);
    CHECK_INT(lens_st(0.05, -1, 0, 0, 1, 0, 0, 0, 0, 0), DOF_ERR_F_NUMBER);
    CHECK_INT(lens_st(0.05, NAN, 0, 0, 1, 0, 0, 0, 0, 0), DOF_ERR_F_NUMBER);
    CHECK_INT(lens_st(0.05, 1e-320, 0, 0, 1, 0, 0, 0, 0, 0), DOF_ERR_F_NUMBER);
    CHECK_INT(lens_st(0.05, INFINITY, 0, 0, 1, 0, 0, 0, 0, 0), DOF_OK);
    CHECK_INT(lens_st(0.05, 2, -0.036, 0, 1, 0, 0, 0, 0, 0), DOF_ERR_FILM);
    CHECK_INT(lens_st(0.05, 2, 0, NAN, 1, 0, 0, 0, 0, 0), DOF_ERR_FILM);
    CHECK_INT(lens_st(0.05, 2, 0, INFINITY, 1, 0, 0, 0, 0, 0), DOF_ERR_FILM);
    CHECK_INT(lens_st(0.05, 2, 0, 0, -1, 0, 0, 0, 0, 0), DOF_ERR_FOCUS);
    CHECK_INT(lens_st(0.05, 2, 0, 0, NAN, 0, 0, 0, 0, 0), DOF_ERR_FOCUS);
    CHECK_INT(lens_st(0.05, 2, 0, 0, -INFINITY, 0, 0, 0, 0, 0), DOF_ERR_FOCUS);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 0.05, 0, 0, 0, 1, 0), DOF_ERR_FOCUS_INSIDE_FOCAL_LENGTH);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 0.01, 0, 0, 0, 1, 0), DOF_ERR_FOCUS_INSIDE_FOCAL_LENGTH);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 0.01, 0, 0, 0, 0, 0), DOF_OK);   /* fixed FOV allows it */
    CHECK_INT(lens_st(0.05, 2, 0, 0, 1, 3, 0, 0, 0, 0), DOF_ERR_APERTURE_SHAPE);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 1, -1, 0, 0, 0, 0), DOF_ERR_APERTURE_SHAPE);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 1, 2, 2, 0, 0, 0), DOF_ERR_BLADES);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 1, 2, 65, 0, 0, 0), DOF_ERR_BLADES);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 1, 2, 3, 0, 0, 0), DOF_OK);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 1, 2, 6, NAN, 0, 0), DOF_ERR_ROTATION);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 1, 0, 0, 0, 2, 0), DOF_ERR_FOV_MODEL);
    CHECK_INT(lens_st(0.05, 2, 0, 0, 1, 0, 0, 0, 0, 2), DOF_ERR_FIT);
    CHECK_INT(dof_lens_resolve(NULL, NULL), DOF_ERR_NULL);
}

static dof_status cam_st(int w, int h, dof_vec3 eye, dof_vec3 at, dof_vec3 up,
                         int hand, double f)
{
    dof_camera cam;
    dof_camera_desc d;
    memset(&d, 0, sizeof d);
    d.lens.focal_length = f;
    d.lens.f_number = 2;
    d.width = w;
    d.height = h;
    d.eye = eye;
    d.look_at = at;
    d.up = up;
    d.handedness = (dof_handedness)hand;
    return dof_camera_init(&cam, &d);
}

static void each_invalid_camera_input_has_its_status(void)
{
    dof_vec3 o = {0, 0, 0}, z = {0, 0, 1}, y = {0, 1, 0}, nan3 = {NAN, 0, 0};
    dof_vec3 big = {1e308, 0, 0}, nbig = {-1e308, 0, 0}, ydiag = {0, 1, 1e-12};
    CHECK_INT(cam_st(640, 480, o, z, y, 0, 0.05), DOF_OK);
    CHECK_INT(cam_st(0, 480, o, z, y, 0, 0.05), DOF_ERR_IMAGE_SIZE);
    CHECK_INT(cam_st(640, -1, o, z, y, 0, 0.05), DOF_ERR_IMAGE_SIZE);
    CHECK_INT(cam_st(65537, 480, o, z, y, 0, 0.05), DOF_ERR_IMAGE_SIZE);
    CHECK_INT(cam_st(65536, 65536, o, z, y, 0, 0.05), DOF_OK);
    CHECK_INT(cam_st(640, 480, o, o, y, 0, 0.05), DOF_ERR_EYE_AT_LOOK_AT);
    CHECK_INT(cam_st(640, 480, o, z, z, 0, 0.05), DOF_ERR_UP_PARALLEL);
    CHECK_INT(cam_st(640, 480, o, y, ydiag, 0, 0.05), DOF_ERR_UP_PARALLEL);
    CHECK_INT(cam_st(640, 480, nan3, z, y, 0, 0.05), DOF_ERR_VECTOR);
    CHECK_INT(cam_st(640, 480, o, nan3, y, 0, 0.05), DOF_ERR_VECTOR);
    CHECK_INT(cam_st(640, 480, o, z, nan3, 0, 0.05), DOF_ERR_VECTOR);
    CHECK_INT(cam_st(640, 480, nbig, big, y, 0, 0.05), DOF_ERR_VECTOR);
    CHECK_INT(cam_st(640, 480, o, z, y, 2, 0.05), DOF_ERR_HANDEDNESS);
    CHECK_INT(cam_st(640, 480, o, z, y, 0, -1), DOF_ERR_FOCAL_LENGTH);
    CHECK_INT(cam_st(640, 480, o, z, y, 0, 1e-200), DOF_ERR_FIELD_OF_VIEW);
    CHECK_INT(dof_camera_init(NULL, NULL), DOF_ERR_NULL);
}

static void optics_reject_bad_arguments(void)
{
    dof_lens l;
    double x = 0, n = 0, f = 0;
    memset(&l, 0, sizeof l);
    l.focal_length = 0.05;
    l.f_number = 2;
    l.focus_distance = 1;
    CHECK_INT(dof_coc_film_s(&l, 0, &x), DOF_ERR_DEPTH);
    CHECK_INT(dof_coc_film_s(&l, -1, &x), DOF_ERR_DEPTH);
    CHECK_INT(dof_coc_film_s(&l, NAN, &x), DOF_ERR_DEPTH);
    CHECK(isnan(dof_coc_film(&l, NAN)));
    CHECK_INT(dof_coc_px_s(&l, 2, 0, 480, &x), DOF_ERR_IMAGE_SIZE);
    CHECK_INT(dof_hyperfocal_s(&l, 0, &x), DOF_ERR_COC);
    CHECK_INT(dof_hyperfocal_s(&l, NAN, &x), DOF_ERR_COC);
    CHECK_INT(dof_limits(&l, -1, &n, &f), DOF_ERR_COC);
    CHECK_INT(dof_depth_for_coc(&l, 1, +1, &x), DOF_ERR_NO_SOLUTION);
    CHECK_INT(dof_depth_for_coc(&l, 1e-5, 0, &x), DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_depth_for_coc(&l, -1, -1, &x), DOF_ERR_COC);
    CHECK_INT(dof_coc_film_s(&l, 1, NULL), DOF_ERR_NULL);
    l.focal_length = -1;
    CHECK_INT(dof_coc_film_s(&l, 1, &x), DOF_ERR_FOCAL_LENGTH);
    CHECK(isnan(dof_vfov(&l)) && isnan(dof_aperture_diameter(&l)));
    CHECK(isnan(dof_coc_px(&l, 1, 640, 480)) && isnan(dof_hyperfocal(&l, 1e-5)));
}

static void every_status_has_a_distinct_sentence(void)
{
    int i, j;
    for (i = 0; i < DOF_STATUS_COUNT; i++) {
        const char *s = dof_status_string((dof_status)i);
        CHECK(s && strlen(s) > 5 && strcmp(s, "unknown status") != 0);
        for (j = 0; j < i; j++)
            CHECK(strcmp(s, dof_status_string((dof_status)j)) != 0);
    }
    CHECK(strcmp(dof_status_string(DOF_STATUS_COUNT), "unknown status") == 0);
    CHECK(strcmp(dof_version(), DOF_VERSION_STRING) == 0);
}

void suite_errors(void)
{
    CHECK_CASES(T(each_invalid_lens_field_has_its_status),
                T(each_invalid_camera_input_has_its_status),
                T(optics_reject_bad_arguments),
                T(every_status_has_a_distinct_sentence));
    RUN_SUITE("errors");
}
