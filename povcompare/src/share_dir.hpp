// Where an installed povcompare and doftrace find the scenes' shared include
// files (libdof.inc, ladder.inc): PREFIX/share/libdof, fixed when the tools
// are built (the Makefile passes it as DOF_SHARE_DIR).
#pragma once

#include <string>
#include <vector>

namespace pc {

// PREFIX/share/libdof as the build was configured.
const char *share_dir();

// The include path for a scene: the -L directories in order, then
// share_dir(), then POV-Ray's standard includes (DOF_POVRAY_INCLUDE_DIR,
// /usr/share/povray-3.7/include): doftrace's order.  The reader searches the including file's own directory
// before any of these (dof_scene_options.include_dirs).
std::vector<std::string> with_share_dir(std::vector<std::string> dirs);

} // namespace pc
