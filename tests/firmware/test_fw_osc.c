/*
 * The controller oscillator (firmware/core/fw_osc) against its theory and
 * against a reference of the same scheme in double precision; the Q31
 * helpers and scale factors it is built from.
 */
#include "sf_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fw_golden.h"
#include "fw_osc.h"
#include "fw_q31.h"
#include "fw_scale.h"

#define Q31_ONE 2147483648.0

static fw_q31_t q31(double x)
{
    return fw_q31_sat((int64_t)llround(x * Q31_ONE));
}

static void test_q31_primitives(void **state)
{
    (void)state;
    assert_int_equal(fw_q31_mul(FW_Q31_MIN, FW_Q31_MIN), FW_Q31_MAX); /* (-1)(-1) saturates */
    assert_int_equal(fw_q31_mul(q31(0.5), q31(0.5)), q31(0.25));
    assert_int_equal(fw_q31_mul(q31(-0.5), q31(0.5)), q31(-0.25));
    assert_int_equal(fw_q31_mul(1, 1 << 30), 1);   /* 0.5 LSB rounds up */
    assert_int_equal(fw_q31_mul(-1, 1 << 30), 0);  /* -0.5 LSB rounds toward +inf */
    assert_int_equal(fw_q31_add(FW_Q31_MAX, 1), FW_Q31_MAX);
    assert_int_equal(fw_q31_sub(FW_Q31_MIN, 1), FW_Q31_MIN);
    assert_int_equal(fw_q31_from_q62(INT64_MAX), FW_Q31_MAX);
    assert_int_equal(fw_q31_from_q62(INT64_MIN), FW_Q31_MIN);
    assert_true(fw_q31_to_q62(-3) == -3 * (INT64_C(1) << 31));
}

/* Reference: the same scheme in double, no saturation. */
typedef struct {
    double v, u;
} ref_t;

static double ref_step(ref_t *r, double theta, double g)
{
    r->u = r->u - theta * r->v + g * r->u;
    r->v = r->v + theta * r->u;
    return r->v;
}

/* Counters stop at UINT32_MAX instead of wrapping back to 0 (they count faults). */
static void test_counters_saturate(void **state)
{
    (void)state;
    assert_int_equal(fw_u32_add_sat(UINT32_MAX - 1u, 5u), UINT32_MAX);
    assert_int_equal(fw_u32_add_sat(7u, 5u), 12u);
    uint32_t count = UINT32_MAX - 1u;
    fw_count_u32(&count);
    assert_int_equal(count, UINT32_MAX);
    fw_count_u32(&count);
    assert_int_equal(count, UINT32_MAX);
}

/*
 * fw_scale_make rounds its 31 significant bits to nearest, so x * c comes
 * out within half an LSB plus |x c| 2^-31 of the exact product; truncating
 * the last bit would allow |x c| 2^-30.  Checked over ratios whose bit
 * after the 31st is set (and others), at |x| near 2^31.
 */
static void test_scale_factors_are_rounded(void **state)
{
    (void)state;
    double worst = 0.0;
    for (uint64_t den = 3; den < 400; den += 7) {
        for (uint64_t num = 1; num < den * 3; num += 5) {
            fw_scale_t c;
            assert_true(fw_scale_make(num, den, false, &c));
            const double exact_c = (double)num / (double)den;
            const int32_t xs[] = {INT32_MAX, -INT32_MAX, 1999999999, -1234567891};
            for (size_t i = 0; i < 4; i++) {
                if (fabs(xs[i] * exact_c) >= 2147483647.0) {
                    continue; /* saturates */
                }
                const double err = fabs(fw_scale_apply(c, xs[i]) - xs[i] * exact_c) - 0.5;
                worst = fmax(worst, err / fabs(xs[i] * exact_c));
            }
        }
    }
    print_message("scale: worst error beyond half an LSB %.3g of |x c| (bound 2^-31 = %.3g)\n", worst, ldexp(1.0, -31));
    assert_true(worst <= ldexp(1.0, -31) * 1.0001);
}

/* A factor of a factor (ADAPTIVE's K3: the base factor times the envelope ratio): within 3 2^-31 of the
 * product of the two exact ratios (each rounded to 2^-31, the product once more), signs multiply, and
 * products past 2^31 or beyond a shift of 62 are refused. */
static void test_scale_products(void **state)
{
    (void)state;
    double worst = 0.0;
    for (uint64_t den = 3; den < 5000; den += 97) {
        for (uint64_t num = 1; num < 3 * den; num += 37) {
            fw_scale_t a, b, p;
            assert_true(fw_scale_make(num * 1000003u, den, num % 2u == 0u, &a));  /* ~1e6: a K3 factor's size */
            assert_true(fw_scale_make(den + num, den, false, &b));               /* a ratio >= 1 */
            assert_true(fw_scale_times(a, b, &p));
            const double exact = (num % 2u == 0u ? -1.0 : 1.0) * (double)(num * 1000003u) / (double)den *
                                 (double)(den + num) / (double)den;
            const double got = ldexp((double)p.mult, -(int)p.shift);
            worst = fmax(worst, fabs(got / exact - 1.0));
            assert_true(p.mult == 0 || (labs(p.mult) >= (1L << 30) && labs(p.mult) < (1L << 31)));
        }
    }
    print_message("scale: products of factors within %.3g of the exact (bound 3 2^-31 = %.3g)\n", worst,
                  3.0 * ldexp(1.0, -31));
    assert_true(worst <= 3.0 * ldexp(1.0, -31));
    fw_scale_t big, p = {.mult = 5, .shift = 1};
    assert_true(fw_scale_make(UINT64_C(1) << 30, 1, false, &big)); /* 2^30 */
    assert_false(fw_scale_times(big, big, &p));                     /* 2^60: does not fit */
    assert_int_equal(p.mult, 5);                                    /* untouched */
    fw_scale_t tiny;
    assert_true(fw_scale_make(1, UINT64_C(1) << 40, false, &tiny)); /* 2^-40 */
    assert_false(fw_scale_times(tiny, tiny, &p));                   /* 2^-80: past a shift of 62 */
    fw_scale_t zero;
    assert_true(fw_scale_make(0, 1, false, &zero));
    assert_true(fw_scale_times(zero, big, &p));
    assert_int_equal(fw_scale_apply(p, 123456), 0);
    assert_false(fw_scale_times(big, big, NULL));
}

/* Factors that cannot be held are refused, and a rounding that carries into a new bit is renormalised. */
static void test_scale_factor_limits(void **state)
{
    (void)state;
    fw_scale_t c = {.mult = 7, .shift = 3};
    assert_false(fw_scale_make(1, 0, false, &c));                        /* den 0 */
    assert_false(fw_scale_make(1, UINT64_C(1) << 62, false, &c));        /* den too large */
    assert_false(fw_scale_make(UINT64_C(1) << 31, 1, false, &c));        /* 2^31 does not fit */
    assert_false(fw_scale_make(1, 1, false, NULL));
    assert_int_equal(c.mult, 7);                                         /* untouched */
    /* (2^31 - 1/2) / 1 rounds up to 2^31 with shift 0: refused */
    assert_false(fw_scale_make((UINT64_C(1) << 32) - 1u, 2, false, &c));
    /* 1 - 2^-33 rounds up to 1 = 2^30 * 2^-30: the carry renormalises to 30 significant bits */
    assert_true(fw_scale_make((UINT64_C(1) << 33) - 1u, UINT64_C(1) << 33, false, &c));
    assert_int_equal(c.mult, 1 << 30);
    assert_int_equal(c.shift, 30);
    assert_int_equal(fw_scale_apply(c, 123456789), 123456789);
    assert_true(fw_scale_make(0, 5, false, &c));
    assert_int_equal(fw_scale_apply(c, INT32_MAX), 0);
}

static void test_zero_is_an_equilibrium(void **state)
{
    (void)state;
    fw_osc_t osc;
    fw_osc_init(&osc, 0);
    for (int n = 0; n < 1000; n++) {
        assert_int_equal(fw_osc_step(&osc, q31(0.2), q31(0.05)), 0);
    }
}

static void test_frequency_matches_the_scheme(void **state)
{
    (void)state;
    /* wc = 2 pi 5.5 Hz at 330 Hz: theta = 0.1047; the scheme's frequency is
     * 2 asin(theta/2)/T, above wc by theta^2/24 = 4.6e-4 */
    const double fs = 330.0, wc = 2 * M_PI * 5.5, theta = wc / fs;
    fw_osc_t osc;
    fw_osc_init(&osc, q31(0.5));
    double prev = 0.5, first = -1, last = -1;
    int crossings = 0;
    for (int n = 1; n <= 20000; n++) {
        const double v = fw_osc_step(&osc, q31(theta), 0) / Q31_ONE;
        if (prev < 0.0 && v >= 0.0) {
            const double t = (n - 1 + (-prev) / (v - prev)) / fs;
            if (first < 0) {
                first = t;
            }
            last = t;
            crossings++;
        }
        prev = v;
    }
    const double omega = 2 * M_PI * (crossings - 1) / (last - first);
    const double theory = 2.0 * asin(0.5 * q31(theta) / Q31_ONE) * fs;
    print_message("osc: %.9f rad/s measured, %.9f scheme theory, wc %.9f (theta^2/24 = %.2e)\n", omega, theory, wc,
                  theta * theta / 24);
    assert_double_near(omega / theory, 1.0, 1e-7);
    assert_double_near(omega / wc - 1.0, theta * theta / 24.0, 2e-6);
}

static void test_undamped_amplitude_bounded_over_a_million_steps(void **state)
{
    (void)state;
    fw_osc_t osc;
    fw_osc_init(&osc, q31(0.6));
    const fw_q31_t theta = q31(2 * M_PI * 11.0 / 1000.0 / 2.0);
    double early = 0.0, late = 0.0;
    for (int n = 0; n < 1000000; n++) {
        const double v = fabs(fw_osc_step(&osc, theta, 0) / Q31_ONE);
        if (n < 100000) {
            early = fmax(early, v);
        } else if (n >= 900000) {
            late = fmax(late, v);
        }
    }
    print_message("osc: peak |V| %.9f early, %.9f after 1e6 steps\n", early, late);
    assert_double_near(late / early, 1.0, 1e-6);
}

static void test_damped_residual_is_bounded(void **state)
{
    (void)state;
    fw_osc_t osc;
    fw_osc_init(&osc, q31(1e-3));
    for (int n = 0; n < 200000; n++) {
        (void)fw_osc_step(&osc, q31(0.1), q31(-0.01));
    }
    int worst = 0;
    for (int n = 0; n < 1000; n++) {
        const int v = abs(fw_osc_step(&osc, q31(0.1), q31(-0.01)));
        worst = v > worst ? v : worst;
    }
    /* Rounding's dead band: once |g u| < 1/2 of u's LSB the damping product
     * rounds away, so the decay stops near |u| ~ 1/(2|g|) of u's LSB, which is
     * 8 of V's (u is Q28).  Bound it by 1/|g| u-LSB: 800 V-LSB here, 3.7e-7 of
     * full scale (Q15 states leave per cent). */
    print_message("osc: zero-input residual %d LSB (%.1e of full scale)\n", worst, worst / Q31_ONE);
    assert_true(worst <= 800);
}

/* While V sits on its clamp the law keeps driving u: a strong coupling (g = 0.2 a step, K3 y2dot T on the
 * wing's limit cycle at K3 2/rad) carries u past twice full scale, and the firmware must follow the law there
 * (Q30 saturated u at 2 and left it: hil/README.md). */
static void test_u_follows_a_strong_pump_past_twice_full_scale(void **state)
{
    (void)state;
    fw_osc_t osc;
    fw_osc_init(&osc, q31(0.9));
    const double theta = 0.057, g = 0.2;
    double v = 0.9, u = 0.0, u_peak = 0.0, worst = 0.0;
    for (int n = 0; n < 16; n++) {
        (void)fw_osc_step(&osc, q31(theta), q31(g));
        u = u - theta * v + g * u; /* the same scheme in double, clamp on V alone */
        v = fmax(-1.0, fmin(1.0, v + theta * u));
        u_peak = fmax(u_peak, fabs(u));
        worst = fmax(worst, fmax(fabs(osc.v_q31 / Q31_ONE - v), fabs(8.0 * osc.u_q28 / Q31_ONE - u)));
    }
    print_message("osc: pumped u peaks at %.2f of full scale; worst difference from double %.1e\n", u_peak, worst);
    assert_true(u_peak > 2.0 && u_peak < 8.0);
    assert_true(worst < 1e-7);
}

static void test_full_scale_drive_saturates_without_wrapping(void **state)
{
    (void)state;
    fw_osc_t osc;
    fw_osc_init(&osc, q31(0.01));
    const fw_q31_t theta = q31(0.2);
    int clamped = 0;
    int32_t prev = osc.v_q31;
    for (int n = 0; n < 20000; n++) {
        const int32_t v = fw_osc_step(&osc, theta, q31(0.05)); /* negative damping */
        clamped += osc.clamped;
        /* a step moves V by at most theta |u| <= 8 theta full scale: no wrap from +max to -max */
        assert_true(llabs((long long)v - (long long)prev) <= 8 * (long long)theta + 8);
        prev = v;
    }
    assert_true(clamped > 0);
}

/* Golden comparison over 10 s: retuned theta and a coupling g from a synthetic y2dot. */
static void golden(double fs)
{
    const double T = 1.0 / fs;
    fw_osc_t osc;
    fw_osc_init(&osc, q31(0.05));
    ref_t ref = {osc.v_q31 / Q31_ONE, 0.0};
    fw_golden_t gold = {0};
    const int steps = (int)(10.0 * fs);
    for (int n = 0; n < steps; n++) {
        const double t = n * T;
        const double wc = 2 * M_PI * (5.5 + 0.5 * sin(0.3 * t)); /* retuning on the fly */
        const double y2dot = 0.4 * cos(2 * M_PI * 11.0 * t);
        const double g = T * (3.0 * y2dot - 1.0);                /* K3 = 3 1/rad, mu_c = 1 1/s */
        const fw_q31_t th_q = q31(wc * T), g_q = q31(g);
        const double v = fw_osc_step(&osc, th_q, g_q) / Q31_ONE;
        const double r = ref_step(&ref, th_q / Q31_ONE, g_q / Q31_ONE);
        fw_golden_add(&gold, v, r);
    }
    print_message("osc golden at %.0f Hz: max |V - V_ref| = %.2e full scale, SNR %.1f dB\n", fs, gold.err_max,
                  fw_golden_snr_db(&gold));
    fw_golden_assert(&gold);
}

static void test_golden_330_hz(void **state)
{
    (void)state;
    golden(330.0);
}

static void test_golden_1_khz(void **state)
{
    (void)state;
    golden(1000.0);
}

static void test_two_half_runs_equal_one_run(void **state)
{
    (void)state;
    fw_osc_t whole, half;
    fw_osc_init(&whole, q31(0.3));
    fw_osc_init(&half, q31(0.3));
    for (int n = 0; n < 5000; n++) {
        (void)fw_osc_step(&whole, q31(0.15), q31(0.001 * sin(n * 0.01)));
    }
    for (int n = 0; n < 2500; n++) {
        (void)fw_osc_step(&half, q31(0.15), q31(0.001 * sin(n * 0.01)));
    }
    fw_osc_t resumed;
    memcpy(&resumed, &half, sizeof resumed); /* the state is all there is */
    for (int n = 2500; n < 5000; n++) {
        (void)fw_osc_step(&resumed, q31(0.15), q31(0.001 * sin(n * 0.01)));
    }
    assert_int_equal(resumed.v_q31, whole.v_q31);
    assert_int_equal(resumed.u_q28, whole.u_q28);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_q31_primitives),
        cmocka_unit_test(test_counters_saturate),
        cmocka_unit_test(test_scale_factors_are_rounded),
        cmocka_unit_test(test_scale_products),
        cmocka_unit_test(test_scale_factor_limits),
        cmocka_unit_test(test_zero_is_an_equilibrium),
        cmocka_unit_test(test_frequency_matches_the_scheme),
        cmocka_unit_test(test_undamped_amplitude_bounded_over_a_million_steps),
        cmocka_unit_test(test_damped_residual_is_bounded),
        cmocka_unit_test(test_u_follows_a_strong_pump_past_twice_full_scale),
        cmocka_unit_test(test_full_scale_drive_saturates_without_wrapping),
        cmocka_unit_test(test_golden_330_hz),
        cmocka_unit_test(test_golden_1_khz),
        cmocka_unit_test(test_two_half_runs_equal_one_run),
    };
    return cmocka_run_group_tests_name("firmware/osc", tests, NULL, NULL);
}
