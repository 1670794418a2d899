#!/usr/bin/python3
"""compare.py SCENARIO OUT: the table and figure of hil/compare.

Reads OUT/plant/LAW-SPEED/history.csv (the plant's reference controller) and
OUT/can-*/history.csv (the firmware over CAN), writes OUT/compare.md (also
printed) and OUT/compare.png, and checks ADAPTIVE's bars (hil/README.md):

  worst      the LCO level (mode 2's RMS about its mean over the 500 steps
             before activation) over the worst 500-step window's from one
             window after the last kick on (step 7000 in the scenario);
  median     the same over the median window;
  suppress   seconds from activation until the two-cycle RMS first falls
             below 1/5 of the LCO level;
  recovery   seconds from each kick after activation until the two-cycle
             RMS is back below 1/10 of the LCO level ('never' if it is not);
  peak T, peak V, and the static torque: the mean torque over the windows
  (with the mean shift of y2 against the LCO's mean).

Bars: ADAPTIVE's worst >= 20 at the scenario's speed in the plant and over
CAN (no loss) within 20 % of each other; ADAPTIVE's worst >= TRACKING's at
every speed and with the loss; ADAPTIVE's peak torque <= 1.2 x TRACKING's.
Exit 0 when they hold, 1 otherwise.
"""
import math
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plant", "tools"))
from evaluate import load_scenario, read_history, run_status  # noqa: E402
from windows import ac_rms, first_below, window_rms  # noqa: E402

WINDOW = 500
TWO_CYCLES = 110
BAR_WORST = 20.0


def figures(h, on, kicks, steps):
    y, n = h["y2"], len(h["y2"])
    after = max([on] + kicks) + WINDOW
    if n < steps + 1 or n < after + WINDOW:
        return None  # a run that stopped short (or is still running)
    dt = (h["t_s"][-1] - h["t_s"][0]) / max(1, n - 1)
    lco = ac_rms(y, on - WINDOW, on)
    wins = window_rms(y, after, WINDOW)
    if not wins or lco <= 0.0:
        return None

    def seconds_below(start, level):
        steps_below = first_below(y, start, TWO_CYCLES, level)
        return math.inf if steps_below is None else steps_below * dt

    lco_mean = sum(y[on - WINDOW:on]) / WINDOW
    tail_mean = sum(y[after:]) / len(y[after:])
    return {
        "lco": lco,
        "worst": lco / max(wins),
        "median": lco / statistics.median(wins),
        "suppress_s": seconds_below(on, lco / 5.0),
        "recovery_s": [seconds_below(k, lco / 10.0) for k in kicks if k > on],
        "peak_T": max(abs(q) for q in h["torque"][on:]),
        "peak_V": max(abs(v) for v in h["V"][on:]),
        "static_T": sum(h["torque"][after:]) / len(h["torque"][after:]),
        "shift": tail_mean - lco_mean,
        "windows": [lco / w for w in wins],
    }


def seconds(x):
    return "never" if math.isinf(x) else f"{x:.2f}"


def row(label, speed, f):
    if f is None:
        return f"| {label} | {speed} | (no run) | | | | | | | |"
    rec = " / ".join(seconds(r) for r in f["recovery_s"]) or "-"
    return (f"| {label} | {speed} | 1/{f['worst']:.1f} | 1/{f['median']:.0f} | {seconds(f['suppress_s'])} | {rec} | "
            f"{f['peak_T']:.0f} | {f['peak_V']:.2f} | {f['static_T']:.0f} | {f['shift'] * 1e3:+.1f} |")


def plot(out, series, speeds, by_speed):
    data = os.path.join(out, "compare_speeds.dat")
    with open(data, "w") as f:
        f.write("# speed tracking_worst adaptive_worst tracking_median adaptive_median\n")
        for v in speeds:
            t, a = by_speed.get(("tracking", v)), by_speed.get(("adaptive", v))
            f.write(f"{v} {t['worst'] if t else 'nan'} {a['worst'] if a else 'nan'} "
                    f"{t['median'] if t else 'nan'} {a['median'] if a else 'nan'}\n")
    lines = ["set terminal pngcairo size 1100,900", f"set output '{out}/compare.png'", "set datafile separator ','",
             "set multiplot layout 2,1", "set xlabel 'step'", "set ylabel 'y2 (tip twist, rad)'",
             "plot " + ", ".join(f"'{p}' using 1:'y2' with lines title '{t}'" for t, p in series),
             "set datafile separator whitespace", "set logscale y", "set xlabel 'speed [m/s]'",
             "set ylabel 'LCO RMS / window RMS'", "set key left top", f"set arrow from graph 0, first {BAR_WORST} "
             f"to graph 1, first {BAR_WORST} nohead dt 2", f"set label 'bar 1/{BAR_WORST:.0f}' at graph 0.02, "
             f"first {BAR_WORST * 1.15}",
             f"plot '{data}' using 1:2 with linespoints pt 7 title 'TRACKING worst window', "
             f"'' using 1:3 with linespoints pt 5 title 'ADAPTIVE worst window', "
             f"'' using 1:4 with linespoints dt 2 pt 6 title 'TRACKING median', "
             f"'' using 1:5 with linespoints dt 2 pt 4 title 'ADAPTIVE median'",
             "unset multiplot"]
    try:
        subprocess.run(["gnuplot"], input="\n".join(lines), text=True, check=True, capture_output=True)
        return True
    except (OSError, subprocess.CalledProcessError):
        return False


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: compare.py SCENARIO OUT")
    sc = load_scenario(sys.argv[1])
    out = sys.argv[2]
    on = sc["on"]
    steps = sc["steps"]
    kicks = [k[0] for k in sc["disturb"]]
    base = sc["speed"]
    uf = sc["flutter_speed"]
    if on is None or steps is None or base is None or uf is None or not sc["laws"]:
        print(f"compare.py: {sys.argv[1]} needs 'on', 'steps', 'speed', 'flutter_speed' and a 'law'", file=sys.stderr)
        sys.exit(2)
    speeds = [base] + [round(x * uf, 2) for x in sc["speeds"]]
    loss = f"{sc['loss_pct']:g}%" if sc["loss_pct"] is not None else "?"
    laws = [law["mode"] for law in sc["laws"]]
    by_speed, series = {}, []
    table = ["| law | speed [m/s] | worst | median | suppress [s] | recovery per kick [s] | peak torque [N m/m] | "
             "peak V | static torque [N m/m] | y2 mean shift [mrad] |", "|---|---|---|---|---|---|---|---|---|---|"]
    for law in laws:
        for v in speeds:
            p = os.path.join(out, "plant", f"{law}-{v:.2f}" if v != base else f"{law}-{base}",
                             "history.csv")
            if not os.path.exists(p):
                p = os.path.join(out, "plant", f"{law}-{v}", "history.csv")
            complete = os.path.exists(p) and run_status(os.path.dirname(p)) == "complete"
            f = figures(read_history(p), on, kicks, steps) if complete else None
            by_speed[(law, v)] = f
            label = law.upper() + f" (plant, {v / uf:.2f} U_F)"
            table.append(row(label, f"{v:g}", f))
            if v == base and f is not None:
                series.append((f"{law.upper()} (plant)", p))
    can = {}
    for tag, label in [(f"can-{law}-loss", f"{law.upper()} (firmware over CAN, {loss} loss)") for law in laws] + \
                      [("can-adaptive", "ADAPTIVE (firmware over CAN)")]:
        p = os.path.join(out, tag, "history.csv")
        complete = os.path.exists(p) and run_status(os.path.dirname(p)) == "complete"
        f = figures(read_history(p), on, kicks, steps) if complete else None
        can[tag] = f
        table.append(row(label, f"{base:g}", f))
        if tag == "can-adaptive" and f is not None:
            series.append(("ADAPTIVE (firmware over CAN)", p))

    bars = []
    a_plant = by_speed.get(("adaptive", base))
    a_can = can.get("can-adaptive")
    bars.append((f"ADAPTIVE in the plant at {base:g} m/s: every window from step {max(kicks) + WINDOW} "
                 f"<= 1/{BAR_WORST:.0f} of the LCO", a_plant is not None and a_plant["worst"] >= BAR_WORST))
    if a_can is not None:
        bars.append((f"ADAPTIVE over CAN: every window <= 1/{BAR_WORST:.0f} of the LCO", a_can["worst"] >= BAR_WORST))
        bars.append(("ADAPTIVE over CAN within 20 % of the plant's (worst window)",
                     a_plant is not None and abs(a_can["worst"] / a_plant["worst"] - 1.0) <= 0.2))
    for v in speeds:
        t, a = by_speed.get(("tracking", v)), by_speed.get(("adaptive", v))
        bars.append((f"{v:g} m/s: ADAPTIVE's worst window at least TRACKING's",
                     t is not None and a is not None and a["worst"] >= t["worst"]))
        bars.append((f"{v:g} m/s: ADAPTIVE's peak torque <= 1.2 x TRACKING's",
                     t is not None and a is not None and a["peak_T"] <= 1.2 * t["peak_T"]))
    t, a = can.get("can-tracking-loss"), can.get("can-adaptive-loss")
    if t is not None and a is not None:
        bars.append((f"{loss} loss: ADAPTIVE's worst window at least TRACKING's", a["worst"] >= t["worst"]))

    text = "\n".join(table)
    with open(os.path.join(out, "compare.md"), "w") as fo:
        fo.write(text + "\n")
    print(text)
    if not plot(out, series, speeds, by_speed):
        print("compare: gnuplot failed: no compare.png")
    ok = all(b for _, b in bars)
    for t_, b in bars:
        print(f"  {'ok  ' if b else 'FAIL'} {t_}")
    print(f"compare: {out}/compare.md, {out}/compare.png pass={'yes' if ok else 'no'}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
