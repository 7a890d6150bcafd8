// povcompare merge DIR: the tables of a job list's run, from DIR/jobs/plan.json
// and each job's DIR/jobs/ID.json, checked before anything is written
// (docs/jobs.md): every job has a result, every result is whole, of this
// format version, ran with the plan's settings and the same tool versions.
#include "args.hpp"
#include "commands.hpp"
#include "jobs.hpp"
#include "table.hpp"

#include <iostream>
#include <map>
#include <sstream>
#include <sys/stat.h>

namespace pc {

namespace {

bool exists(const std::string &p)
{
    struct stat st;
    return stat(p.c_str(), &st) == 0;
}

// The object in `path` with the given format and this version, else a
// clear error naming the file and what was expected.
Json read_versioned(const std::string &path, const char *format)
{
    Json j = parse_json(path);
    auto fail = [&](const std::string &what) {
        throw std::runtime_error(path + ": " + what);
    };
    if (!j.is_object() || json_text(j, "format") != format)
        fail(std::string("not a ") + format + " (expected a JSON object with \"format\": \"" + format + "\")");
    auto v = j.find("version");
    if (v == j.end() || !v->is_number_integer())
        fail("no format version (expected \"version\": " + std::to_string(kJobFormatVersion) + ")");
    if (v->get<long long>() != kJobFormatVersion)
        fail("format version " + v->dump() + "; this povcompare reads version " +
             std::to_string(kJobFormatVersion) + " (run the jobs again with this povcompare)");
    return j;
}

// The first key where two settings objects differ, as "KEY: A against B".
std::string first_difference(const Json &a, const Json &b)
{
    for (auto it = a.begin(); it != a.end(); ++it) {
        auto o = b.find(it.key());
        if (o == b.end())
            return it.key() + ": " + it->dump() + " against (absent)";
        if (*o != *it)
            return it.key() + ": " + it->dump() + " against " + o->dump();
    }
    for (auto it = b.begin(); it != b.end(); ++it)
        if (a.find(it.key()) == a.end())
            return it.key() + ": (absent) against " + it->dump();
    return "";
}

} // namespace

int merge_dir(const std::string &dir, bool quiet)
{
    std::string plan_path = dir + "/jobs/plan.json";
    if (!exists(plan_path)) {
        std::cerr << "povcompare: merge: " << plan_path << " not found: DIR is the --out of a "
                  << "`compare|sweep|corpus ... --emit-jobs FILE` run\n";
        return 2;
    }
    Json pj = read_versioned(plan_path, "povcompare job plan");
    Plan plan;
    plan.out = dir;
    plan.quiet = quiet;
    try {
        plan.command = jstr(pj, "command");
        plan.settings = jobj(pj, "settings");
        for (auto &j : jarr(pj, "jobs"))
            plan.jobs.push_back({jstr(j, "id"), jobj(j, "what")});
    } catch (const std::exception &e) {
        throw std::runtime_error(plan_path + ": " + e.what());
    }
    if (plan.command != "compare" && plan.command != "sweep" && plan.command != "corpus")
        throw std::runtime_error(plan_path + ": unknown command '" + plan.command + "'");

    // every job's result, or why there is none
    std::vector<std::string> absent;
    std::vector<Json> results;
    for (auto &job : plan.jobs) {
        std::string rp = dir + "/jobs/" + job.id + ".json", fp = dir + "/jobs/" + job.id + ".failed.json";
        if (exists(rp)) {
            results.push_back(read_versioned(rp, "povcompare job result"));
            continue;
        }
        std::string why = "missing (not run, or killed before it finished)";
        if (exists(fp)) {
            why = "failed";
            try {
                Json f = parse_json(fp);
                std::string m = json_text(f, "message");
                // its first lines: what failed and the start of the log
                std::stringstream ms(m);
                std::string line;
                for (int k = 0; k < 4 && std::getline(ms, line);)
                    if (!line.empty())
                        why += (k++ ? "\n      " : ": ") + line;
            } catch (const std::exception &) {
                why += " (its failure record " + fp + " is unreadable)";
            }
        }
        absent.push_back(job.id + ": " + why);
    }
    if (!absent.empty()) {
        std::cerr << "povcompare: merge: " << absent.size() << " of " << plan.jobs.size()
                  << " jobs have no result, so no table is written:\n";
        for (auto &a : absent)
            std::cerr << "  " << a << "\n";
        std::cerr << "povcompare: merge: run those jobs again (GNU Parallel: the same command with "
                     "--joblog FILE --resume-failed), then merge\n";
        return 2;
    }

    // the same command, settings and job; one set of tool versions
    std::vector<std::string> refused;
    std::map<std::string, std::vector<std::string>> by_tools;
    for (size_t i = 0; i < results.size(); i++) {
        const Json &r = results[i];
        const JobSpec &job = plan.jobs[i];
        std::string rp = dir + "/jobs/" + job.id + ".json";
        try {
            if (jstr(r, "command") != plan.command)
                refused.push_back(job.id + ": a " + jstr(r, "command") + " job in a " + plan.command + " plan");
            else if (jstr(r, "job") != job.id)
                refused.push_back(job.id + ": the file holds job " + jstr(r, "job"));
            else if (jobj(r, "settings") != plan.settings)
                refused.push_back(job.id + ": other settings than the plan's (" +
                                  first_difference(plan.settings, jobj(r, "settings")) + ")");
            else if (jobj(r, "what") != job.what)
                refused.push_back(job.id + ": rendered something else than the plan's job (" +
                                  first_difference(job.what, jobj(r, "what")) + ")");
            jobj(r, "result");
            jstr(r, "host");
            by_tools[jobj(r, "tools").dump()].push_back(job.id);
        } catch (const std::exception &e) {
            throw std::runtime_error(rp + ": " + e.what());
        }
    }
    if (!refused.empty()) {
        std::cerr << "povcompare: merge: refusing to merge " << dir << ": results that do not belong to "
                  << plan_path << ":\n";
        for (auto &s : refused)
            std::cerr << "  " << s << "\n";
        return 2;
    }
    if (by_tools.size() > 1) {
        std::cerr << "povcompare: merge: refusing to merge " << dir << ": the jobs ran with different tool "
                  << "versions:\n";
        for (auto &t : by_tools) {
            std::cerr << "  " << t.first << ":";
            for (auto &id : t.second)
                std::cerr << " " << id;
            std::cerr << "\n";
        }
        return 2;
    }
    std::vector<Json> payloads;
    for (auto &r : results)
        payloads.push_back(r["result"]);
    auto tab = plan.command == "compare" ? compare_tabulate
             : plan.command == "sweep"   ? sweep_tabulate
                                         : corpus_tabulate;
    return tab(plan, payloads);
}

int cmd_merge(int argc, char **argv)
{
    std::string dir;
    bool quiet = false;
    Args a(argc, argv);
    while (a.next()) {
        if (a.is("--quiet") || a.is("-q"))
            quiet = true;
        else if (a.is_option())
            a.unknown();
        else if (!dir.empty())
            a.fail("merge takes one directory, got '" + dir + "' and '" + a.arg() + "'");
        else
            dir = a.arg();
    }
    if (dir.empty())
        usage_error("merge needs the directory of a job list's run (its --out DIR)");
    return merge_dir(dir, quiet);
}

} // namespace pc
