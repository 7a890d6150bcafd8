#include "jobs.hpp"

#include "args.hpp"
#include "card_rows.hpp"
#include "run.hpp"
#include "table.hpp"

#include "dof.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace pc {

namespace {

// A word for sh: as it is when it holds only characters sh leaves alone,
// else in single quotes (a quote inside as '\'').
std::string sh_quote(const std::string &s)
{
    bool plain = !s.empty();
    for (char c : s)
        if (!(std::isalnum((unsigned char)c) || std::strchr("_./=,:@%+-", c)))
            plain = false;
    if (plain)
        return s;
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string self_path()
{
    char buf[4096];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    return n > 0 ? std::string(buf, (size_t)n) : std::string("povcompare");
}

std::string cwd()
{
    char buf[4096];
    if (!getcwd(buf, sizeof buf))
        throw std::runtime_error("cannot tell the current directory (the job lines start there)");
    return buf;
}

std::string host_name()
{
    char buf[256] = {0};
    if (gethostname(buf, sizeof buf - 1) != 0)
        return "unknown";
    return buf;
}

std::string utc_now()
{
    std::time_t t = std::time(nullptr);
    char b[32];
    std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return b;
}

// The first line of a program's --version output that holds `key`; "" if
// the program cannot be run.
std::string version_line(const std::string &exe, const std::string &key)
{
    RunResult r = run_command({exe, "--version"});
    std::stringstream ss(r.log);
    std::string line;
    while (std::getline(ss, line))
        if (line.find(key) != std::string::npos)
            return line;
    return "";
}

std::string result_path(const Plan &p, const std::string &id) { return p.out + "/jobs/" + id + ".json"; }
std::string failed_path(const Plan &p, const std::string &id) { return p.out + "/jobs/" + id + ".failed.json"; }

// Runs one job and writes its result; true on success.  A failure is
// reported on stderr; a job run from a list (`listed`) also leaves its
// failure record for merge, while the serial run, which stops at the
// failure, leaves nothing but the complete results of the jobs before it.
bool run_one(const Plan &p, const JobSpec &job, const Json &tools, const RunJob &run, bool listed)
{
    auto t0 = std::chrono::steady_clock::now();
    std::string started = utc_now();
    Json payload;
    std::string failure;
    try {
        payload = run(job);
    } catch (const std::exception &e) {
        failure = e.what();
    }
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Json r = Json::object();
    r["format"] = failure.empty() ? "povcompare job result" : "povcompare job failure";
    r["version"] = kJobFormatVersion;
    r["command"] = p.command;
    r["job"] = job.id;
    r["what"] = job.what;
    r["settings"] = p.settings;
    r["tools"] = tools;
    r["host"] = host_name();
    r["started"] = started;
    r["wall_s"] = wall;
    if (!failure.empty()) {
        r["message"] = failure;
        // a failure replaces an earlier result: the job's last run decides
        std::remove(result_path(p, job.id).c_str());
        if (listed) {
            make_dirs(p.out + "/jobs");
            write_file(failed_path(p, job.id), r.dump(1) + "\n");
            std::cerr << "povcompare: job " << job.id << " failed: " << failure << std::endl;
        } else {
            std::cerr << "povcompare: " << failure << std::endl;
        }
        return false;
    }
    r["result"] = payload;
    make_dirs(p.out + "/jobs");
    // written whole under a temporary name, then renamed (write_file): a
    // job killed before this line leaves no result
    write_file(result_path(p, job.id), r.dump(1) + "\n");
    std::remove(failed_path(p, job.id).c_str());
    return true;
}

void write_plan(const Plan &p)
{
    Json j = Json::object();
    j["format"] = "povcompare job plan";
    j["version"] = kJobFormatVersion;
    j["command"] = p.command;
    j["settings"] = p.settings;
    Json jobs = Json::array();
    for (auto &job : p.jobs)
        jobs.push_back({{"id", job.id}, {"what", job.what}});
    j["jobs"] = jobs;
    make_dirs(p.out + "/jobs");
    write_file(p.out + "/jobs/plan.json", j.dump(1) + "\n");
}

} // namespace

JobOptions take_job_options(int &argc, char **argv)
{
    JobOptions jo;
    int k = 2;
    for (int i = 2; i < argc; i++) {
        bool emit = !std::strcmp(argv[i], "--emit-jobs"), job = !std::strcmp(argv[i], "--job");
        if (emit || job) {
            if (i + 1 >= argc || !argv[i + 1][0])
                usage_error(std::string(argv[i]) + (emit ? " needs a file name" : " needs a job id"));
            (emit ? jo.emit_file : jo.job) = argv[++i];
            continue;
        }
        argv[k++] = argv[i];
    }
    argc = k;
    if (!jo.emit_file.empty() && !jo.job.empty())
        usage_error("--emit-jobs writes the job list and --job runs one of its jobs: give one of them");
    return jo;
}

std::string job_id(size_t index, const std::string &name)
{
    char b[16];
    std::snprintf(b, sizeof b, "%04zu-", index + 1);
    std::string id = b;
    for (char c : name)
        id += std::isalnum((unsigned char)c) || std::strchr("._@-", c) ? c : '_';
    return id;
}

Json tool_versions(const std::string &doftrace, const std::string &povray)
{
    Json t = Json::object();
    t["povcompare"] = std::string("povcompare (libdof) ") + dof_version();
    if (!doftrace.empty())
        t["doftrace"] = version_line(doftrace, "doftrace");
    if (!povray.empty())
        t["povray"] = version_line(povray, "POV-Ray");
    return t;
}

int run_plan(const Plan &plan, const JobOptions &jo, int argc, char **argv, const std::function<Json()> &versions,
             const RunJob &run)
{
    if (!jo.emit_file.empty()) {
        // cd to where the command ran, so relative paths mean what they
        // meant here (a remote host must see the same file system there)
        std::string head = "cd " + sh_quote(cwd()) + " && " + sh_quote(self_path());
        for (int i = 1; i < argc; i++)
            head += " " + sh_quote(argv[i]);
        std::ostringstream list;
        for (auto &job : plan.jobs)
            list << head << " --job " << sh_quote(job.id) << "\n";
        write_plan(plan);
        write_file(jo.emit_file, list.str());
        std::cerr << "povcompare: " << plan.jobs.size() << " jobs written to " << jo.emit_file
                  << "; run them, then: povcompare merge " << plan.out << std::endl;
        return 0;
    }
    Json tools = versions();
    if (!jo.job.empty()) {
        for (auto &job : plan.jobs)
            if (job.id == jo.job)
                return run_one(plan, job, tools, run, true) ? 0 : 2;
        std::string ids;
        for (auto &job : plan.jobs)
            ids += " " + job.id;
        usage_error("--job: this command line plans no job '" + jo.job + "'; its jobs are" + ids);
    }
    for (auto &job : plan.jobs)
        if (!run_one(plan, job, tools, run, false))
            return 2;
    write_plan(plan);
    return merge_dir(plan.out, plan.quiet);
}

double jnum(const Json &j, const char *k)
{
    auto it = j.find(k);
    if (it != j.end() && it->is_null())
        return NAN;
    if (it == j.end() || !it->is_number())
        throw std::runtime_error(std::string("expected a number '") + k + "'");
    return it->get<double>();
}

int jint(const Json &j, const char *k)
{
    auto it = j.find(k);
    if (it == j.end() || !it->is_number_integer())
        throw std::runtime_error(std::string("expected an integer '") + k + "'");
    return it->get<int>();
}

std::string jstr(const Json &j, const char *k)
{
    auto it = j.find(k);
    if (it == j.end() || !it->is_string())
        throw std::runtime_error(std::string("expected a string '") + k + "'");
    return it->get<std::string>();
}

bool jbool(const Json &j, const char *k)
{
    auto it = j.find(k);
    if (it == j.end() || !it->is_boolean())
        throw std::runtime_error(std::string("expected true or false '") + k + "'");
    return it->get<bool>();
}

const Json &jarr(const Json &j, const char *k)
{
    auto it = j.find(k);
    if (it == j.end() || !it->is_array())
        throw std::runtime_error(std::string("expected an array '") + k + "'");
    return *it;
}

const Json &jobj(const Json &j, const char *k)
{
    auto it = j.find(k);
    if (it == j.end() || !it->is_object())
        throw std::runtime_error(std::string("expected an object '") + k + "'");
    return *it;
}

Json jval(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

} // namespace pc
