# hil/scenario.sh, sourced by hil/run and hil/loop: a scenario file's
# directives (hil/README.md), read in one place.  $scenario is the file.
#
#   scenario_value NAME   the value of the last "NAME VALUE" line ('' if none)
#   scenario_kicks        STEP:MODE:AMP of every "disturb STEP MODE AMP" line
#   scenario_modes        "STEP LAW GAINS..." of every "at STEP mode LAW GAINS..." line
#   scenario_read         config, speed and steps (SF_HIL_CONFIG and
#                         SF_HIL_STEPS override them) into those variables

scenario_value() {
    sed -n "s/^[[:space:]]*$1[[:space:]]\{1,\}\([^#]*\).*/\1/p" "$scenario" | tail -n 1 | sed 's/[[:space:]]*$//'
}

scenario_kicks() {
    sed -n 's/^[[:space:]]*disturb[[:space:]]\{1,\}\([0-9]*\)[[:space:]]\{1,\}\([0-9]*\)[[:space:]]\{1,\}\([^ #]*\).*/\1:\2:\3/p' \
        "$scenario"
}

scenario_modes() {
    sed -n 's/^[[:space:]]*at[[:space:]]\{1,\}\([0-9]*\)[[:space:]]\{1,\}mode[[:space:]]\{1,\}\([a-z]*\)\(.*\)/\1 \2 \3/p' \
        "$scenario"
}

scenario_read() {
    config=${SF_HIL_CONFIG:-$(scenario_value config)}
    speed=$(scenario_value speed)
    steps=${SF_HIL_STEPS:-$(scenario_value steps)}
}
