/*
 * sf_test.h - what every cmocka suite here includes.
 *
 * cmocka 1.1.5's assert_in_range() compares as unsigned, so negative bounds
 * pass or fail wrongly: use assert_int_between() for signed values.
 */
#ifndef SF_TEST_H
#define SF_TEST_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#define assert_int_between(value, lo, hi)                                                     \
    do {                                                                                      \
        const long long sf_v_ = (long long)(value);                                           \
        const long long sf_lo_ = (long long)(lo);                                             \
        const long long sf_hi_ = (long long)(hi);                                             \
        if (sf_v_ < sf_lo_ || sf_v_ > sf_hi_) {                                               \
            fail_msg("%s = %lld not in [%lld, %lld]", #value, sf_v_, sf_lo_, sf_hi_);        \
        }                                                                                     \
    } while (0)

#define assert_double_near(value, expected, tol)                                              \
    do {                                                                                      \
        const double sf_v_ = (double)(value);                                                 \
        const double sf_e_ = (double)(expected);                                              \
        if (!(sf_v_ - sf_e_ <= (tol) && sf_e_ - sf_v_ <= (tol))) {                           \
            fail_msg("%s = %.12g, expected %.12g +- %.3g", #value, sf_v_, sf_e_, (double)(tol)); \
        }                                                                                     \
    } while (0)

/* n bytes from 2n hex digits (test vectors written as the standards print them). */
static inline void sf_test_hex(const char *digits, uint8_t *out, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        unsigned v;
        assert_int_equal(sscanf(&digits[2 * i], "%2x", &v), 1);
        out[i] = (uint8_t)v;
    }
}

#endif
