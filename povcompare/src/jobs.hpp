// Job lists: compare, sweep and corpus planned as independent jobs, each
// writing its own result file, and merged into the tables the serial run
// writes (docs/jobs.md has the result format and the merge's rules).
//
// A command plans its jobs from its command line alone (deterministic: the
// same command line gives the same jobs with the same ids), then either
//   - writes them as a job list (--emit-jobs FILE: one shell command a
//     line) and the plan (DIR/jobs/plan.json), running nothing;
//   - runs one of them (--job ID, what a line of the list does), writing
//     DIR/jobs/ID.json, or DIR/jobs/ID.failed.json when it fails;
//   - or, the serial run, writes the plan, runs every job in turn, and
//     merges: the same code as `povcompare merge DIR`, so the two cannot
//     drift apart.
// A job is the unit whose renders must run on one host: every time ratio
// the tables show is formed within one job.
#pragma once

#include "json_read.hpp"

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pc {

// The version of the plan and result files; merge refuses any other.
constexpr int kJobFormatVersion = 5;

// One job of a plan: its id (a file name: DIR/jobs/ID.json) and what it
// renders (its own settings: the scene, a variant, a size).
struct JobSpec {
    std::string id;
    Json what;
};

struct Plan {
    std::string command;          // "compare", "sweep" or "corpus"
    std::string out;              // DIR
    Json settings;                // every option that shapes a result, shared by all jobs
    std::vector<JobSpec> jobs;
    bool quiet = false;           // the merge prints no summary (not part of a result)
};

// --emit-jobs FILE and --job ID, taken out of argv (argc shrinks) before
// the command reads its own options; `line` is what is left, the command
// line a job's shell command repeats.
struct JobOptions {
    std::string emit_file, job;
};
JobOptions take_job_options(int &argc, char **argv);

// A job id from an index and a name: "0003-ladder-disk"; characters other
// than letters, digits and . _ @ - become '_'.
std::string job_id(size_t index, const std::string &name);

// The version lines of the tools a job runs: povcompare's own, and
// doftrace's and POV-Ray's when their paths are not empty ("" for a tool
// that cannot be run: the job itself then fails on it).
Json tool_versions(const std::string &doftrace, const std::string &povray);

// A job that fails throws this (message: what failed, with the renderer's
// log); any other exception fails the job the same way.
struct JobFailed : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Runs one job; returns its result (the command's own JSON object).
using RunJob = std::function<Json(const JobSpec &)>;

// What a command does once it has planned (see the top of this file).
// argc/argv: the command line without the job options; `tools` gives the
// versions a result records (tool_versions; called only when a job runs).
// Returns the exit status.
int run_plan(const Plan &plan, const JobOptions &jo, int argc, char **argv, const std::function<Json()> &tools,
             const RunJob &run);

// Reads DIR/jobs/plan.json and every job's result, checks them (docs/jobs.md)
// and builds the command's tables: `povcompare merge DIR`.
int merge_dir(const std::string &dir, bool quiet = false);

// The tables of each command from its plan and its jobs' results, in plan
// order (compare.cpp, sweep.cpp, corpus.cpp).  A result that lacks a field
// throws std::runtime_error naming the job.
int compare_tabulate(const Plan &plan, const std::vector<Json> &results);
int sweep_tabulate(const Plan &plan, const std::vector<Json> &results);
int corpus_tabulate(const Plan &plan, const std::vector<Json> &results);

// Reading a result's payload: j[k] as a number (null is NaN: a NaN is
// written as null), an integer, a string, a bool, an array or an object;
// a field absent or of another type throws std::runtime_error naming it.
double jnum(const Json &j, const char *k);
int jint(const Json &j, const char *k);
std::string jstr(const Json &j, const char *k);
bool jbool(const Json &j, const char *k);
const Json &jarr(const Json &j, const char *k);
const Json &jobj(const Json &j, const char *k);
// A double as JSON: null when not finite (JSON has no NaN).
Json jval(double v);

} // namespace pc
