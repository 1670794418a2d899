#!/usr/bin/python3
"""windows.py HISTORY.csv [--on STEP] [--from STEP] [--window N] [--column y2]

Suppression figures from a `wingsim run` history: the RMS of a modal
coordinate about its own mean (the oscillation) and its raw RMS, over
consecutive windows of N steps (500), against the N steps before the
controller came on (--on).  Prints the reference window, the worst and the
median window from --from on (with their ratios to the reference), the
dominant frequency before activation (upward crossings of the mean), and
the peaks of V and the torque after it.  For the study in plant/README.md.
"""
import argparse
import csv
import math
import statistics


def envelope(y, t, on, end):
    """Each cycle's half peak-to-peak about the 500-step moving mean after step `on` (cycles found by upward
    crossings, at least 8 steps apart so noise is not a cycle), the modulation depth (max - min) / (max + min)
    from the third cycle on, and the period between the envelope's successive maxima (beating), in seconds.
    ([], nan, nan) with fewer than 7 cycles."""
    amps, times = [], []
    lo = hi = None
    last_up = None
    m = 0.0
    for k in range(max(on, 250) + 1, end):
        if k % 25 == 0 or last_up is None:
            seg = y[max(0, k - 250):k + 250]
            m = sum(seg) / len(seg)
        x0, x1 = y[k - 1] - m, y[k] - m
        lo = x1 if lo is None else min(lo, x1)
        hi = x1 if hi is None else max(hi, x1)
        if x0 < 0.0 <= x1 and (last_up is None or k - last_up >= 8):
            if last_up is not None:
                amps.append(0.5 * (hi - lo))
                times.append(t[k])
            last_up = k
            lo = hi = None
    if len(amps) <= 6:
        return [], float("nan"), float("nan")
    peaks = [i for i in range(1, len(amps) - 1) if amps[i] > amps[i - 1] and amps[i] >= amps[i + 1]
             and amps[i] == max(amps[max(0, i - 5):i + 6])]
    depth = (max(amps[2:]) - min(amps[2:])) / (max(amps[2:]) + min(amps[2:]))
    period = (times[peaks[-1]] - times[peaks[0]]) / (len(peaks) - 1) if len(peaks) > 1 else float("nan")
    return amps, depth, period


def ac_rms(y, lo, hi):
    """RMS of y[lo:hi] about its own mean: the oscillation without the static shift."""
    seg = y[lo:hi]
    mean = sum(seg) / len(seg)
    return math.sqrt(sum((x - mean) ** 2 for x in seg) / len(seg))

def window_rms(y, start, window):
    """ac_rms of each whole window of `window` samples from `start` to the end."""
    return [ac_rms(y, lo, lo + window) for lo in range(start, len(y) - window + 1, window)]


def first_below(y, start, window, level):
    """Steps from `start` until the ac_rms over the next `window` samples first falls below `level`; None if never."""
    for k in range(start, len(y) - window):
        if ac_rms(y, k, k + window) < level:
            return k - start
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("history")
    ap.add_argument("--on", type=int, default=4500)
    ap.add_argument("--from", dest="start", type=int, default=6000)
    ap.add_argument("--to", type=int, default=0)
    ap.add_argument("--window", type=int, default=500)
    ap.add_argument("--column", default="y2")
    a = ap.parse_args()
    with open(a.history) as f:
        rows = list(csv.DictReader(f))
    y = [float(r[a.column]) for r in rows]
    t = [float(r["t_s"]) for r in rows]
    v = [float(r["V"]) for r in rows]
    torque = [float(r["torque"]) for r in rows]
    end = a.to if a.to > 0 else len(y)

    def stats(lo, hi):
        seg = y[lo:hi]
        mean = sum(seg) / len(seg)
        ac = math.sqrt(sum((x - mean) ** 2 for x in seg) / len(seg))
        raw = math.sqrt(sum(x * x for x in seg) / len(seg))
        return ac, raw, mean

    ref_ac, ref_raw, ref_mean = stats(a.on - a.window, a.on)
    first = max(0, a.on - 2000)
    seg = y[first:a.on]
    mean = sum(seg) / len(seg)
    ups = [t[first + k] for k in range(1, len(seg)) if seg[k - 1] < mean <= seg[k]]
    freq = (len(ups) - 1) / (ups[-1] - ups[0]) if len(ups) > 2 else float("nan")
    print(f"reference {a.on - a.window}-{a.on}: {a.column} AC RMS {ref_ac:.4e}, raw RMS {ref_raw:.4e}, "
          f"mean {ref_mean:+.4e}; frequency before {freq:.3f} Hz")
    wins = []
    for lo in range(a.start, end - a.window + 1, a.window):
        ac, raw, m = stats(lo, lo + a.window)
        wins.append((ac, raw, m, lo))
    if not wins:
        print("no window after --from")
        return
    worst = max(wins)
    med = statistics.median(w[0] for w in wins)
    print(f"windows {a.start}-{end}: worst AC RMS {worst[0]:.4e} at {worst[3]} (1/{ref_ac / worst[0]:.1f} of the "
          f"reference), median {med:.4e} (1/{ref_ac / med:.1f}); raw RMS there {worst[1]:.4e}, mean {worst[2]:+.4e}")
    print("per window (AC RMS / reference): " + " ".join(f"{w[3]}:{w[0] / ref_ac:.3f}" for w in wins))
    amps, depth, period = envelope(y, t, a.on, end)
    if amps:
        print(f"envelope after {a.on}: cycle amplitude {min(amps[2:]):.4e}..{max(amps[2:]):.4e}, modulation depth "
              f"{depth:.2f}, beating period {period:.2f} s")
    after = slice(a.on, end)
    print(f"after {a.on}: peak |V| {max(abs(x) for x in v[after]):.4f} V, peak torque "
          f"{max(torque[after]):.1f} N m/m, mean torque {sum(torque[after]) / max(1, end - a.on):.1f} N m/m")


if __name__ == "__main__":
    main()
