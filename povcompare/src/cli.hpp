// Command-line pieces the povcompare commands share.
#pragma once

#include "dof.h"

#include <cstdio>
#include <string>

namespace pc {

// "WxH" with both sides 1 .. DOF_MAX_IMAGE_SIDE and nothing after it.
inline bool parse_size(const std::string &s, int &w, int &h)
{
    int a = 0, b = 0;
    char x = 0, extra = 0;
    if (std::sscanf(s.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || x != 'x' || a < 1 ||
        b < 1 || a > DOF_MAX_IMAGE_SIDE || b > DOF_MAX_IMAGE_SIDE)
        return false;
    w = a;
    h = b;
    return true;
}

} // namespace pc
