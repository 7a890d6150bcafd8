// Running the two renderers as child processes, timed.
#pragma once

#include <string>
#include <vector>

namespace pc {

struct RunResult {
    int status = -1;          // exit status (or -1 if it could not start / died)
    double wall_s = 0;        // wall-clock time
    double cpu_s = 0;         // user + system CPU time of the child
    std::string log;          // its stderr and stdout, last few kB
};

// Runs argv[0] (searched on PATH when it has no '/') with the arguments,
// waits, and times it.  Never throws for a failing child: see status.
RunResult run_command(const std::vector<std::string> &argv);

// The directory of the running executable (where doftrace is built beside
// povcompare), or "." if it cannot be told.
std::string program_dir();

// The executable a name resolves to on PATH, or "" if none.
std::string find_executable(const std::string &name);

struct RenderSpec {
    std::string scene;        // path of the .pov file
    std::string out_exr;      // where to write
    int width = 640, height = 480;
    int spp = 0;              // 0: the scene's DOF_Samples
    int threads = 2;
    std::vector<std::string> declares;      // "Name=value"
    std::vector<std::string> include_dirs;
    std::string extra;        // libdof: "--sampler random" etc. (split on spaces)
    std::string povray_stats; // POV-Ray: write its render statistics (+GS) to a file of this
                              // name, no directory: POV-Ray puts it beside out_exr and
                              // refuses a path elsewhere
};

RunResult render_libdof(const std::string &doftrace, const RenderSpec &r);
RunResult render_povray(const std::string &povray, const RenderSpec &r);

} // namespace pc
