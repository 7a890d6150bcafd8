// Reading named channels of a scanline OpenEXR file (OpenEXRCore), for the
// channels OpenCV's reader drops (libdof's Z and id).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace pc {

// The channel `name` of `path` as a CV_32F image; an empty Mat and a reason
// in `why` if the file or the channel cannot be read.
cv::Mat read_exr_channel(const std::string &path, const std::string &name, std::string &why);

} // namespace pc
