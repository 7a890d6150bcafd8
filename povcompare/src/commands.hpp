// povcompare's commands: the table main() dispatches through.  Each entry
// point gets the whole argv (argv[1] is the command's name) and returns the
// exit status: 0 success, 1 a target off tolerance or a failed measurement,
// 2 a bad command line, a bad scene or a failed renderer.  An exception
// that leaves a command is reported by main() as "povcompare: WHAT", exit 2.
#pragma once

namespace pc {

int cmd_compare(int argc, char **argv);   // compare.cpp
int cmd_corpus(int argc, char **argv);    // corpus.cpp
int cmd_export(int argc, char **argv);    // export.cpp
int cmd_measure(int argc, char **argv);   // measure.cpp
int cmd_merge(int argc, char **argv);     // merge.cpp
int cmd_parity(int argc, char **argv);    // parity.cpp
int cmd_report(int argc, char **argv);    // report/report.cpp
int cmd_sweep(int argc, char **argv);     // sweep.cpp

struct Command {
    const char *name;
    int (*run)(int argc, char **argv);
};

inline constexpr Command commands[] = {
    {"compare", cmd_compare}, {"corpus", cmd_corpus}, {"export", cmd_export}, {"measure", cmd_measure}, {"merge", cmd_merge},
    {"parity", cmd_parity},
    {"report", cmd_report},   {"sweep", cmd_sweep},
};

} // namespace pc
