// Reading named channels of a scanline OpenEXR file (OpenEXRCore), for the
// channels OpenCV's reader drops (libdof's Z and id).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace pc {

// The channel `name` of `path` as a CV_32F image; an empty Mat and a reason
// in `why` if the file or the channel cannot be read.
cv::Mat read_exr_channel(const std::string &path, const std::string &name, std::string &why);

// A double (or float) header attribute of an OpenEXR file, e.g. doftrace's
// libdofCameraRays; NaN when absent or unreadable.
double read_exr_double_attr(const std::string &path, const std::string &name);

} // namespace pc
