#!/usr/bin/python3
"""fw_icount - exact instructions per control step, from a QEMU execution trace.

usage: qemu-system-arm ... -singlestep -d exec,nochain -D /dev/stdout | fw_icount.py [BAR]

With -singlestep every executed instruction is one "Trace" line naming its
function.  A control step is one call of fw_app_on_frame that handled a
WING_SENSE frame (decode + track + integrate + encode): from its first
instruction until control is back in the function that called it.  Other
calls are counted apart: commands (CTRL_MODE held, CTRL_ADAPT), and the
CTRL_AUTH calls that verified a MAC (one AES-CMAC: fw_auth_check and the
cipher under it), reported as the whole call (the command applied too,
whose gain set-up divides in 64 bits) and as the verification alone.  Prints key=value lines for `make bench` and the worst step's
instructions by function.  SysTick under -icount counts in 40-instruction
ticks; this count is exact.
"""
import collections
import sys


def main():
    steps, commands, verifications, mac_alone = [], [], [], []
    crypto = ("fw_auth_check", "fw_cmac", "fw_aes_encrypt", "sub_shift", "mix_columns", "add_round_key", "xtime",
              "sf_secoc_data", "sf_secoc_mac", "rebuilt", "mac_matches")
    worst = None
    current, caller, prev = None, None, None
    for line in sys.stdin:
        if not line.startswith("Trace"):
            continue
        name = line.rstrip().rsplit(None, 1)[-1]
        if current is None:
            if name == "fw_app_on_frame" and prev != "fw_app_on_frame":
                current, caller = collections.Counter(), prev
                current[name] += 1
        elif name == caller:
            total = sum(current.values())
            if "sf_wing_sense_unpack" in current:
                steps.append(total)
                if worst is None or total > sum(worst.values()):
                    worst = current
            elif "fw_aes_encrypt" in current:
                verifications.append(total)
                mac_alone.append(sum(current[k] for k in crypto))
            else:
                commands.append(total)
            current = None
        else:
            current[name] += 1
        prev = name
    if not steps:
        print("fw_icount: no control step in the trace", file=sys.stderr)
        return 1
    print(f"fw_instructions_per_step_max={max(steps)}")
    print(f"fw_instructions_per_step_mean={sum(steps) // len(steps)}")
    print(f"fw_steps_counted={len(steps)}")
    if commands:
        print(f"fw_instructions_per_command_max={max(commands)}")
    if verifications:
        print(f"fw_instructions_per_ctrl_auth_max={max(verifications)}")
        print(f"fw_instructions_per_mac_verification_max={max(mac_alone)}")
        print(f"fw_mac_verifications_counted={len(verifications)}")
    print("fw_worst_step_by_function=" + ",".join(f"{k}:{v}" for k, v in worst.most_common()))
    if len(sys.argv) > 1:
        bar = int(sys.argv[1])
        print(f"fw_step_bar: worst step {max(steps)} <= {bar} instructions: {'met' if max(steps) <= bar else 'MISSED'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
