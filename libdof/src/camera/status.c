/* Status strings and the version. */
#include "dof.h"

const char *dof_version(void) { return DOF_VERSION_STRING; }

const char *dof_status_string(dof_status status)
{
    switch (status) {
    case DOF_OK: return "success";
    case DOF_ERR_NULL: return "a required pointer argument is NULL";
    case DOF_ERR_FOCAL_LENGTH: return "the focal length must be a finite number greater than 0";
    case DOF_ERR_F_NUMBER: return "the f-number must be 0 (pinhole), positive, or infinite (pinhole), and f/N finite";
    case DOF_ERR_FILM: return "the film width and height must be finite and positive (0 selects 36 x 24 mm)";
    case DOF_ERR_FOCUS: return "the focus distance must be positive (finite or infinite; 0 selects infinity)";
    case DOF_ERR_FOCUS_INSIDE_FOCAL_LENGTH: return "the focus-breathing model needs a focus distance greater than the focal length";
    case DOF_ERR_APERTURE_SHAPE: return "the aperture shape must be disk, square or polygon";
    case DOF_ERR_BLADES: return "a polygon aperture needs 3 to 64 blades";
    case DOF_ERR_ROTATION: return "the aperture rotation must be a finite angle";
    case DOF_ERR_FOV_MODEL: return "the field-of-view model must be fixed or breathing";
    case DOF_ERR_FIT: return "the film fit must be vertical or horizontal";
    case DOF_ERR_FIELD_OF_VIEW: return "the lens and film give a field of view too wide to represent";
    case DOF_ERR_IMAGE_SIZE: return "the image width and height must be between 1 and 65536 pixels";
    case DOF_ERR_VECTOR: return "eye, look_at and up must be finite vectors";
    case DOF_ERR_EYE_AT_LOOK_AT: return "eye and look_at must differ";
    case DOF_ERR_UP_PARALLEL: return "up must be non-zero and not parallel to the view direction";
    case DOF_ERR_HANDEDNESS: return "handedness must be left or right";
    case DOF_ERR_DEPTH: return "the depth must be positive (finite or infinite)";
    case DOF_ERR_COC: return "the circle of confusion must be a finite number, positive (or 0 where allowed)";
    case DOF_ERR_OUT_OF_RANGE: return "an argument is outside its documented range";
    case DOF_ERR_NO_SOLUTION: return "no depth has the requested blur";
    case DOF_ERR_IO: return "a file could not be opened, read or written";
    case DOF_ERR_SYNTAX: return "the scene file is malformed";
    case DOF_ERR_UNSUPPORTED: return "the scene uses something libdof does not support";
    case DOF_ERR_SCENE: return "the scene holds an invalid value";
    case DOF_ERR_LIMIT: return "a documented limit would be exceeded";
    case DOF_ERR_NO_MEMORY: return "out of memory";
    case DOF_STATUS_COUNT: break;
    }
    return "unknown status";
}
