#include "check.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures_in_test, passed, failed;
static const char *filter;

void check_fail(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    if (failures_in_test++ >= 5)
        return;   /* a broken loop should not flood the log */
    fprintf(stderr, "  %s:%d: ", file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

void check_suite(const char *suite, const check_case *cases, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        char full[256];
        snprintf(full, sizeof full, "%s.%s", suite, cases[i].name);
        if (filter && !strstr(full, filter))
            continue;
        failures_in_test = 0;
        cases[i].fn();
        if (failures_in_test) {
            failed++;
            fprintf(stderr, "FAIL %s (%d failed checks)\n", full, failures_in_test);
        } else {
            passed++;
            printf("ok   %s\n", full);
        }
    }
}

/* Every suite of the unit-test binary. */
void suite_lens(void);
void suite_camera(void);
void suite_sampling(void);
void suite_errors(void);
void suite_scene(void);
void suite_identifiers(void);
void suite_trace(void);
void suite_helpers(void);

int main(int argc, char **argv)
{
    filter = argc > 1 ? argv[1] : NULL;
    suite_lens();
    suite_camera();
    suite_sampling();
    suite_helpers();
    suite_errors();
    suite_scene();
    suite_identifiers();
    suite_trace();
    printf("unit tests: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : (passed ? 0 : 1);
}
