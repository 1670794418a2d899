/*
 * libFuzzer target for the scenario reader (`make check`), seeded with the
 * shipped scenarios: any bytes as a scenario file.
 *
 * Invariants: no undefined behaviour or out-of-bounds access (ASan, UBSan);
 * a refusal always says where ("NAME:" first); and what is accepted is
 * what the language allows - actions in step order and inside the steps,
 * each action's text one line's worth with no blank at either end, every
 * gain and schedule field inside its message's range (a line split or a
 * number half-read would break one of these).
 */
#include <stdlib.h>
#include <string.h>

#include "scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *in, size_t size);

static void check(int ok)
{
    if (!ok) {
        abort();
    }
}

static void check_law(const scenario_law_t *law)
{
    check(law->mode == SF_MODE_OFF || law->mode == SF_MODE_FIXED || law->mode == SF_MODE_TRACKING ||
          law->mode == SF_MODE_ADAPTIVE);
    check(law->wc >= 0.0 && law->wc <= 131.07 && law->mu_c >= 0.0 && law->mu_c <= 65.535 && law->k3 >= -327.67 &&
          law->k3 <= 327.67);
    sf_frame_t frame;
    const sf_ctrl_mode_t zero = {0};
    const sf_ctrl_mode_t m = scenario_mode_command(law, &zero);
    check(sf_ctrl_mode_pack(&m, 0u, &frame) == SF_OK); /* SF_SATURATED would be a value out of range */
}

int LLVMFuzzerTestOneInput(const uint8_t *in, size_t size)
{
    static scenario_t s;
    char err[512];
    if (scenario_parse("fuzz", (const char *)in, size, &s, err, sizeof err) != 0) {
        check(strncmp(err, "fuzz:", 5) == 0);
        return 0;
    }
    check(s.n_actions <= SCENARIO_MAX_ACTIONS && s.n_kicks <= SCENARIO_MAX_KICKS && s.n_laws <= SCENARIO_MAX_LAWS);
    for (size_t i = 0; i < s.n_actions; i++) {
        const scenario_action_t *a = &s.actions[i];
        const size_t len = strlen(a->text);
        check(a->step >= 1 && (i == 0 || a->step >= s.actions[i - 1].step) && (s.steps == 0 || a->step <= s.steps));
        check(len >= 1 && len <= SCENARIO_LINE_MAX && a->text[0] != ' ' && a->text[len - 1] != ' ');
        check(strpbrk(a->text, "#\t\r\n") == NULL);
        if (a->verb == SCENARIO_MODE) {
            check_law(&a->law);
        } else if (a->verb == SCENARIO_ADAPT) {
            sf_frame_t frame;
            const sf_ctrl_adapt_t defaults = {.k3_max_centi_rad = 800, .env_hold_ms = 200, .k3_release_pct = 20,
                                              .v_limit_pct = 80, .mu_limit_s = 20, .amp_damping_rad_s = 60};
            const sf_ctrl_adapt_t adapt = scenario_adapt_command(&a->adapt, &defaults);
            check(a->adapt.given != 0u);
            check(sf_ctrl_adapt_pack(&adapt, 0u, &frame) == SF_OK);
        }
    }
    for (size_t i = 0; i < s.n_laws; i++) {
        check_law(&s.laws[i]);
        check(s.laws[i].mode != SF_MODE_OFF);
    }
    check(s.speed >= 0.0 && s.speed <= SCENARIO_MAX_SPEED && s.steps >= 0 && s.steps <= SCENARIO_MAX_STEPS);
    return 0;
}
