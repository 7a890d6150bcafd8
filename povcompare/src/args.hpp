// The command-line reader every povcompare command uses: options one by
// one, each value checked whole (no trailing junk, in range), and a bad
// command line reported as "povcompare: OPTION expects WHAT, got 'VALUE'"
// with exit status 2.
//
// Do this:
//     Args a(argc, argv);                 // argv[1] is the command
//     while (a.next())
//         if (a.is("--spp")) spp = a.integer(1, DOF_MAX_SAMPLES);
//         else if (a.is_option()) a.unknown();
//         else scenes.push_back(a.arg());
#pragma once

#include <string>
#include <vector>

namespace pc {

// Prints "povcompare: MSG (see --help)" on stderr and exits 2.
[[noreturn]] void usage_error(const std::string &msg);

// "WxH" with both sides 1 .. DOF_MAX_IMAGE_SIDE and nothing after it.
bool parse_size(const std::string &s, int &w, int &h);

// A Name=decimal-number declaration, as both renderers read it alike
// (POV-Ray reads only a leading number from Declare=, 1/10 as 1); anything
// else is a usage_error naming --declare.
void check_declare(const std::string &d);

// "A" or "A,B", both >= 0: a bound of A + B x predicted CoC.  A is in px for
// compare's and measure's tolerances, in standard errors for parity's.
struct Tolerance {
    bool set = false;
    double a = 0, b = 0;
};

class Args {
  public:
    // Reports a bad command line and does not return (usage_error, or a
    // command's own wording).
    using Fail = void (*)(const std::string &msg);

    // Reads argv[first ..]; argv[1] is the command.
    Args(int argc, char **argv, int first = 2, Fail fail = usage_error);

    // Moves to the next argument; false past the last.
    bool next();
    const std::string &arg() const { return arg_; }
    bool is(const char *name) const { return arg_ == name; }
    // Starts with '-': an option (so a scene or directory may not).
    bool is_option() const { return !arg_.empty() && arg_[0] == '-'; }

    [[noreturn]] void fail(const std::string &msg) const;
    [[noreturn]] void unknown() const;

    // The option's value: the next argument, whatever it is; "OPTION needs
    // WHAT" when there is none.
    std::string text(const std::string &what);
    // A decimal integer lo..hi.
    int integer(int lo, int hi);
    // A finite decimal number >= lo (or > lo when `above`).
    double number(double lo, bool above);
    // WxH (parse_size).
    void size(int &w, int &h);
    // A or A,B (Tolerance).
    Tolerance tolerance();
    // Comma-separated integers lo..hi, at least one.
    std::vector<int> integers(int lo, int hi);
    // Comma-separated non-empty names, at least one.
    std::vector<std::string> names(const std::string &what);
    // One of `choices`.
    std::string choice(const std::vector<std::string> &choices);
    // Name=decimal-number (check_declare).
    std::string declare();

  private:
    [[noreturn]] void expected(const std::string &what, const std::string &got) const;

    int argc_;
    char **argv_;
    int i_;
    std::string arg_;
    Fail fail_;
};

} // namespace pc
