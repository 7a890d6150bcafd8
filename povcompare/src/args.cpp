#include "args.hpp"

#include "dof.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace pc {

void usage_error(const std::string &msg)
{
    std::cerr << "povcompare: " << msg << " (see --help)" << std::endl;
    std::exit(2);
}

bool parse_size(const std::string &s, int &w, int &h)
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

// [+-]digits[.digits][e[+-]digits], with a digit somewhere before the exponent.
static bool is_decimal(const std::string &v)
{
    size_t i = 0, digits = 0;
    if (i < v.size() && (v[i] == '+' || v[i] == '-'))
        i++;
    while (i < v.size() && std::isdigit((unsigned char)v[i]))
        i++, digits++;
    if (i < v.size() && v[i] == '.') {
        i++;
        while (i < v.size() && std::isdigit((unsigned char)v[i]))
            i++, digits++;
    }
    if (!digits)
        return false;
    if (i < v.size() && (v[i] == 'e' || v[i] == 'E')) {
        size_t e = 0;
        i++;
        if (i < v.size() && (v[i] == '+' || v[i] == '-'))
            i++;
        while (i < v.size() && std::isdigit((unsigned char)v[i]))
            i++, e++;
        if (!e)
            return false;
    }
    return i == v.size();
}

void check_declare(const std::string &d)
{
    size_t eq = d.find('=');
    bool ok = eq != std::string::npos && eq > 0 &&
              (std::isalpha((unsigned char)d[0]) || d[0] == '_') && is_decimal(d.substr(eq + 1));
    for (size_t i = 0; ok && i < eq; i++)
        ok = std::isalnum((unsigned char)d[i]) || d[i] == '_';
    if (!ok)
        usage_error("--declare expects Name=decimal-number (POV-Ray reads expressions like 1/10 as 1), got '" + d + "'");
}

// The whole of `v` as a number: no leading blank, nothing after it.
static bool whole_double(const std::string &v, double &out)
{
    if (v.empty() || std::isspace((unsigned char)v[0]))
        return false;
    char *end = nullptr;
    errno = 0;
    out = std::strtod(v.c_str(), &end);
    return *end == '\0' && errno != ERANGE && std::isfinite(out);
}

static bool whole_long(const std::string &v, long &out)
{
    if (v.empty() || !(std::isdigit((unsigned char)v[0]) || v[0] == '-' || v[0] == '+'))
        return false;
    char *end = nullptr;
    errno = 0;
    out = std::strtol(v.c_str(), &end, 10);
    return *end == '\0' && end != v.c_str() && errno != ERANGE;
}

static std::vector<std::string> split_commas(const std::string &v)
{
    std::vector<std::string> parts;
    size_t p = 0;
    for (;;) {
        size_t k = v.find(',', p);
        parts.push_back(v.substr(p, k == std::string::npos ? std::string::npos : k - p));
        if (k == std::string::npos)
            return parts;
        p = k + 1;
    }
}

Args::Args(int argc, char **argv, int first, Fail fail)
    : argc_(argc), argv_(argv), i_(first - 1), fail_(fail)
{
}

bool Args::next()
{
    if (i_ + 1 >= argc_)
        return false;
    arg_ = argv_[++i_];
    return true;
}

void Args::fail(const std::string &msg) const
{
    fail_(msg);
    std::exit(2);   // a Fail that returns still ends the command line here
}

void Args::unknown() const { fail("unknown option '" + arg_ + "'"); }

void Args::expected(const std::string &what, const std::string &got) const
{
    fail(arg_ + " expects " + what + ", got '" + got + "'");
}

std::string Args::text(const std::string &what)
{
    if (i_ + 1 >= argc_)
        fail(arg_ + " needs " + what);
    return argv_[++i_];
}

int Args::integer(int lo, int hi)
{
    const std::string what = "an integer " + std::to_string(lo) + ".." + std::to_string(hi);
    std::string v = text(what);
    long n = 0;
    if (!whole_long(v, n) || n < lo || n > hi)
        expected(what, v);
    return (int)n;
}

double Args::number(double lo, bool above)
{
    char b[64];
    std::snprintf(b, sizeof b, "a number %s %g", above ? ">" : ">=", lo);
    const std::string what = b;
    std::string v = text(what);
    double x = 0;
    if (!whole_double(v, x) || (above ? !(x > lo) : !(x >= lo)))
        expected(what, v);
    return x;
}

void Args::size(int &w, int &h)
{
    const std::string what = "WxH with sides 1.." + std::to_string(DOF_MAX_IMAGE_SIDE);
    std::string v = text(what);
    if (!parse_size(v, w, h))
        expected(what, v);
}

Tolerance Args::tolerance()
{
    const std::string what = "A or A,B with A, B >= 0";
    std::string v = text(what);
    std::vector<std::string> p = split_commas(v);
    Tolerance t;
    if (p.size() > 2 || !whole_double(p[0], t.a) || !(t.a >= 0) ||
        (p.size() == 2 && (!whole_double(p[1], t.b) || !(t.b >= 0))))
        expected(what, v);
    t.set = true;
    return t;
}

std::vector<int> Args::integers(int lo, int hi)
{
    const std::string what =
        "comma-separated integers " + std::to_string(lo) + ".." + std::to_string(hi);
    std::string v = text(what);
    std::vector<int> out;
    for (auto &s : split_commas(v)) {
        long n = 0;
        if (!whole_long(s, n) || n < lo || n > hi)
            expected(what, v);
        out.push_back((int)n);
    }
    return out;
}

std::vector<std::string> Args::names(const std::string &what)
{
    std::string v = text("comma-separated " + what);
    std::vector<std::string> out = split_commas(v);
    for (auto &s : out)
        if (s.empty())
            expected("comma-separated " + what, v);
    return out;
}

std::string Args::choice(const std::vector<std::string> &choices)
{
    std::string what;
    for (size_t i = 0; i < choices.size(); i++)
        what += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
    std::string v = text(what);
    for (auto &c : choices)
        if (v == c)
            return v;
    expected(what, v);
}

std::string Args::declare()
{
    std::string d = text("Name=value");
    check_declare(d);
    return d;
}

} // namespace pc
