/*
 * test_tier.h - the test tier of the slow Monte-Carlo tests.
 *
 * STRAPSIM_TEST_TIER=quick (set by .ci/run for the ASan+UBSan build) asks
 * for fewer iterations: the sanitizers look for memory errors and undefined
 * behaviour on every code path, which the sample size does not change, and
 * a sanitized iteration costs several release ones. Unset or "full" is the
 * full tier (the README's command, the release run of .ci/run). A test
 * derives its tolerances from the iterations it ran (the standard error
 * scales as 1/√N), so the quick tier checks the same quantities, wider.
 * tests/lib.sh has the same switch for the shell tests (t_tier).
 */
#ifndef STRAPSIM_TEST_TIER_H
#define STRAPSIM_TEST_TIER_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 1 in the quick tier, 0 in the full one; any other value of the variable
 * ends the test with status 2 (a typo must not silently run a tier). */
static inline int test_tier_quick(void)
{
    const char *t = getenv("STRAPSIM_TEST_TIER");
    if (t == NULL || *t == '\0' || strcmp(t, "full") == 0) {
        return 0;
    }
    if (strcmp(t, "quick") == 0) {
        return 1;
    }
    fprintf(stderr, "STRAPSIM_TEST_TIER: '%s' (expected quick or full)\n", t);
    exit(2);
}

/* full or quick by the tier; prints the choice, so a log shows the tier run. */
static inline long test_tier_iterations(long full, long quick)
{
    const long n = test_tier_quick() ? quick : full;
    fprintf(stderr, "# tier %s: %ld iterations\n", test_tier_quick() ? "quick" : "full", n);
    return n;
}

#endif
