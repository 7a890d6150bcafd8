#include "share_dir.hpp"

#ifndef DOF_SHARE_DIR
#define DOF_SHARE_DIR "/usr/local/share/libdof"
#endif
#ifndef DOF_POVRAY_INCLUDE_DIR
#define DOF_POVRAY_INCLUDE_DIR "/usr/share/povray-3.7/include"
#endif

namespace pc {

const char *share_dir() { return DOF_SHARE_DIR; }

std::vector<std::string> with_share_dir(std::vector<std::string> dirs)
{
    bool share = false, povray = false;
    for (auto &d : dirs) {
        share = share || d == DOF_SHARE_DIR;
        povray = povray || d == DOF_POVRAY_INCLUDE_DIR;
    }
    if (!share)
        dirs.push_back(DOF_SHARE_DIR);
    if (!povray)
        dirs.push_back(DOF_POVRAY_INCLUDE_DIR);
    return dirs;
}

} // namespace pc
