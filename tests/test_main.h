/*
 * test_main.h - the main() of a cmocka test program, which every test
 * program wrote out the same way. Include after <cmocka.h>.
 */
#ifndef STRAPSIM_TEST_MAIN_H
#define STRAPSIM_TEST_MAIN_H

/*
 * TEST_MAIN_WITH(setup, teardown, ...) - defines main(void): runs the
 * cmocka_unit_test(...) entries given after the group's setup and teardown
 * (NULL for none) as one group named "tests", in order, and returns
 * cmocka_run_group_tests' status (the number of failed tests).
 */
#define TEST_MAIN_WITH(setup, teardown, ...)                                                       \
    int main(void)                                                                                 \
    {                                                                                              \
        const struct CMUnitTest tests[] = {__VA_ARGS__};                                           \
        return cmocka_run_group_tests(tests, setup, teardown);                                     \
    }

/* TEST_MAIN(...) - TEST_MAIN_WITH without a group setup or teardown. */
#define TEST_MAIN(...) TEST_MAIN_WITH(NULL, NULL, __VA_ARGS__)

#endif
