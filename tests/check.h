/* A small test runner: each suite is a table of named tests; a failed check
 * reports file, line and the values, and the run ends with one summary line
 * "N passed, M failed". */
#ifndef CHECK_H
#define CHECK_H

#include <stddef.h>

typedef void (*check_fn)(void);
typedef struct check_case { const char *name; check_fn fn; } check_case;

void check_fail(const char *file, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
void check_suite(const char *suite, const check_case *cases, size_t n);

#define CHECK(cond) \
    do { if (!(cond)) check_fail(__FILE__, __LINE__, "%s", #cond); } while (0)
#define CHECK_INT(a, b) \
    do { long long a_ = (long long)(a), b_ = (long long)(b); \
         if (a_ != b_) check_fail(__FILE__, __LINE__, "%s == %s: %lld != %lld", \
                                  #a, #b, a_, b_); } while (0)
/* |a - b| <= tol */
#define CHECK_NEAR(a, b, tol) \
    do { double a_ = (a), b_ = (b), t_ = (tol); \
         if (!(fabs(a_ - b_) <= t_)) check_fail(__FILE__, __LINE__, \
             "%s ~ %s: %.17g vs %.17g (|diff| %.3g > %.3g)", #a, #b, a_, b_, \
             fabs(a_ - b_), t_); } while (0)
/* |a - b| <= rel * |b| */
#define CHECK_REL(a, b, rel) \
    do { double a_ = (a), b_ = (b), r_ = (rel); \
         if (!(fabs(a_ - b_) <= r_ * fabs(b_))) check_fail(__FILE__, __LINE__, \
             "%s ~ %s: %.17g vs %.17g (rel %.3g > %.3g)", #a, #b, a_, b_, \
             fabs(a_ - b_) / fabs(b_), r_); } while (0)

#define CHECK_CASES(...) static const check_case cases_[] = { __VA_ARGS__ }
#define T(fn) { #fn, fn }
#define RUN_SUITE(name) check_suite(name, cases_, sizeof cases_ / sizeof cases_[0])

#endif
