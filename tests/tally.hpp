// The C++ tests' PASS/FAIL lines and their tally (tests/test_estimator.cpp,
// tests/test_povray_blur.cpp).
#ifndef TESTS_TALLY_HPP
#define TESTS_TALLY_HPP

#include <cstdarg>
#include <cstdio>

inline int g_passed = 0, g_failed = 0;

// Prints "PASS name: message" or "FAIL name: message" and counts it.
inline void report(bool ok, const char* name, const char* fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    std::printf("%s %s: %s\n", ok ? "PASS" : "FAIL", name, buf);
    std::fflush(stdout);
    (ok ? g_passed : g_failed)++;
}

#endif
