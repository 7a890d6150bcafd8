#include "run.hpp"

#include "share_dir.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace pc {

std::string program_dir()
{
    char buf[4096];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0)
        return ".";
    std::string s(buf, (size_t)n);
    return s.substr(0, s.find_last_of('/'));
}

std::string find_executable(const std::string &name)
{
    if (name.find('/') != std::string::npos)
        return access(name.c_str(), X_OK) == 0 ? name : "";
    const char *path = std::getenv("PATH");
    std::stringstream ss(path ? path : "/usr/bin:/bin");
    std::string dir;
    while (std::getline(ss, dir, ':')) {
        std::string p = (dir.empty() ? "." : dir) + "/" + name;
        struct stat st;
        if (stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(p.c_str(), X_OK) == 0)
            return p;
    }
    return "";
}

RunResult run_command(const std::vector<std::string> &argv)
{
    RunResult r;
    std::string exe = find_executable(argv.at(0));
    if (exe.empty()) {
        r.log = argv[0] + ": not found";
        return r;
    }
    char logname[] = "/tmp/povcompare-log-XXXXXX";
    int logfd = mkstemp(logname);
    if (logfd < 0) {
        r.log = "cannot create a temporary log file";
        return r;
    }
    std::vector<char *> args;
    for (auto &a : argv)
        args.push_back(const_cast<char *>(a.c_str()));
    args.push_back(nullptr);
    struct rusage before, after;
    getrusage(RUSAGE_CHILDREN, &before);
    auto t0 = std::chrono::steady_clock::now();
    pid_t pid = fork();
    int fork_errno = errno;
    if (pid == 0) {
        dup2(logfd, 1);
        dup2(logfd, 2);
        int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0)
            dup2(devnull, 0);
        execv(exe.c_str(), args.data());
        {
            // only async-signal-safe calls between fork and _exit (not
            // strerror): the errno as a number
            const char *m = "cannot execute ";
            char num[16];
            int e = errno, k = (int)sizeof num;
            num[--k] = '\n';
            do {
                num[--k] = (char)('0' + e % 10);
                e /= 10;
            } while (e > 0 && k > 0);
            ssize_t w = write(2, m, strlen(m));
            w = write(2, exe.c_str(), exe.size());
            w = write(2, ": errno ", 8);
            w = write(2, num + k, sizeof num - (size_t)k);
            (void)w;
        }
        _exit(127);
    }
    int ws = 0;
    if (pid > 0)
        while (waitpid(pid, &ws, 0) < 0 && errno == EINTR)
            ;
    auto t1 = std::chrono::steady_clock::now();
    getrusage(RUSAGE_CHILDREN, &after);
    r.wall_s = std::chrono::duration<double>(t1 - t0).count();
    auto secs = [](const timeval &t) { return t.tv_sec + 1e-6 * t.tv_usec; };
    r.cpu_s = secs(after.ru_utime) - secs(before.ru_utime) + secs(after.ru_stime) -
              secs(before.ru_stime);
    r.status = pid > 0 && WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
    close(logfd);
    std::ifstream in(logname, std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    unlink(logname);
    r.log = all.size() > 4000 ? all.substr(all.size() - 4000) : all;
    if (pid < 0)
        r.log = "cannot start " + exe + ": " + std::strerror(fork_errno);
    else if (WIFSIGNALED(ws))
        r.log += "\n(" + exe + " was killed by signal " + std::to_string(WTERMSIG(ws)) + ")";
    return r;
}

RunResult render_libdof(const std::string &doftrace, const RenderSpec &s)
{
    std::vector<std::string> a = {doftrace, s.scene, "-o", s.out_exr, "-W",
                                  std::to_string(s.width), "-H", std::to_string(s.height),
                                  "-t", std::to_string(s.threads), "-q"};
    if (s.spp > 0) {
        a.push_back("-s");
        a.push_back(std::to_string(s.spp));
    }
    for (auto &d : s.include_dirs) {
        a.push_back("-L");
        a.push_back(d);
    }
    std::stringstream ex(s.extra);
    std::string w;
    while (ex >> w)
        a.push_back(w);
    for (auto &d : s.declares)
        a.push_back("Declare=" + d);
    return run_command(a);
}

RunResult render_povray(const std::string &povray, const RenderSpec &s)
{
    // -D no display, -GA quiet, -A no anti-aliasing (focal blur needs none,
    // and AA would rerun the whole blur loop per sub-sample), +FE linear EXR.
    std::vector<std::string> a = {povray, "-D", "-GA", "-A", "+WT" + std::to_string(s.threads),
                                  "+W" + std::to_string(s.width), "+H" + std::to_string(s.height),
                                  "+FE", "+O" + s.out_exr};
    // POV-Ray searches the scene's directory, then these: -L, then the
    // installed share directory (where doftrace looks on its own).
    for (auto &d : with_share_dir(s.include_dirs))
        a.push_back("+L" + d);
    // after -GA, which silences every stream: the statistics alone, to a file
    if (!s.povray_stats.empty())
        a.push_back("+GS" + s.povray_stats);
    if (s.spp > 0)
        a.push_back("Declare=DOF_Samples=" + std::to_string(s.spp));
    for (auto &d : s.declares)
        a.push_back("Declare=" + d);
    a.push_back(s.scene);
    // POV-Ray can exit 0 after a parse error in some builds: the image
    // decides, so an image from an earlier run must not be there to decide.
    unlink(s.out_exr.c_str());
    RunResult r = run_command(a);
    struct stat st;
    if (r.status == 0 && stat(s.out_exr.c_str(), &st) != 0) {
        r.status = 1;
        r.log += "\n(POV-Ray exited 0 but wrote no image " + s.out_exr + ")";
    }
    if (r.status != 0)
        unlink(s.out_exr.c_str());   // no partial image left behind
    return r;
}

} // namespace pc
