#include "share_dir.hpp"

#ifndef DOF_SHARE_DIR
#define DOF_SHARE_DIR "/usr/local/share/libdof"
#endif

namespace pc {

const char *share_dir() { return DOF_SHARE_DIR; }

std::vector<std::string> with_share_dir(std::vector<std::string> dirs)
{
    for (auto &d : dirs)
        if (d == DOF_SHARE_DIR)
            return dirs;
    dirs.push_back(DOF_SHARE_DIR);
    return dirs;
}

} // namespace pc
