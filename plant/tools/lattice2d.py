#!/usr/bin/python3
"""lattice2d.py [--k 0.5] [--panels 6,12,24,48,96]

The limit dt -> 0 of our vortex lattice on a 2D flat plate in harmonic
plunge, in closed form, against Theodorsen: which wake the lattice must meet
for its unsteady lift to converge.  For the study "Why refining the step at a
fixed lattice is not the convergence to seek" in plant/README.md.

The plate (chord 1, N panels of length h) carries a lumped vortex at each
panel's quarter chord and a control point at its three quarters, as the 3D
rings do.  The wake's vorticity, shed at the trailing edge x = 1 and carried
at the free stream, is -(i w / U) G exp(-i w (x - 1) / U) per unit length
(G the plate's total bound circulation).  The wakes compared:

  lumps f s   the vorticity shed over each step (an interval of f h behind
              the edge) lumped at h/4 + (m + s) f h behind it, m the steps
              since: the wake our time stepping sheds at step_fraction = f
              (its rows U dt = f h apart) and shed_offset = s, the rings'
              trailing line a quarter panel behind the edge; taken with
              exact time, so this is the scheme's limit at a fixed wake;
  sheet       a continuous sheet from that trailing line: the limit f -> 0
              of every one of them.

Each row prints the lift amplitude's error in percent at each N.  Needs
python3-numpy and python3-scipy (make deps installs both).
"""
import argparse

import numpy as np
from scipy.special import exp1, hankel2


def theodorsen_lift(k):
    """Theodorsen's lift on a plate of half chord 1/2 in unit plunge at k = w b / U (U = rho = 1)."""
    b, w = 0.5, 2.0 * k
    c_k = hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))
    return np.pi * b * b * w * w - 2.0 * np.pi * b * c_k * 1j * w


# The lumped wake's first 20 chords; beyond them the sheet, which the lumps there differ from by a
# quadrature error that falls as the square of the distance (the lift moves by < 1e-4 against 40 chords).
LUMPED_CHORDS = 20.0


def sheet_w(xc, w, a):
    """The normal velocity at xc of the wake's continuous sheet from x = a to infinity."""
    integral = -np.exp(-1j * w * (xc - 1.0)) * exp1(1j * w * (a - xc))
    return (1j * w / (2.0 * np.pi)) * integral


def lattice_lift(n, k, wake):
    """The lattice's lift with `wake` = ("lumps", f, s) or ("sheet",)."""
    h, w = 1.0 / n, 2.0 * k
    xv = (np.arange(n) + 0.25) * h
    xc = (np.arange(n) + 0.75) * h
    influence = -1.0 / (2.0 * np.pi * (xc[:, None] - xv[None, :]))
    if wake[0] == "lumps":
        _, f, s = wake
        count = int(np.ceil(LUMPED_CHORDS / (f * h)))
        start = 1.0 + np.arange(count) * f * h
        strength = -(np.exp(-1j * w * (start - 1.0)) - np.exp(-1j * w * (start + f * h - 1.0)))
        at = start + 0.25 * h + s * f * h
        wake_w = np.sum(-strength[None, :] / (2.0 * np.pi * (xc[:, None] - at[None, :])), axis=1)
        wake_w += sheet_w(xc, w, 1.0 + count * f * h)
    else:
        wake_w = sheet_w(xc, w, 1.0 + 0.25 * h)
    gamma = np.linalg.solve(influence + wake_w[:, None], np.full(n, 1j * w))
    rings = np.cumsum(gamma)
    return gamma.sum() + np.sum(h * 1j * w * rings)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    ap.add_argument("--k", type=float, default=0.5, help="reduced frequency w b / U (0.5)")
    ap.add_argument("--panels", default="6,12,24,48,96", help="chordwise panel counts")
    a = ap.parse_args()
    panels = [int(p) for p in a.panels.split(",")]
    ref = abs(theodorsen_lift(a.k))
    wakes = [("lumps 1 0 (shipped)", ("lumps", 1.0, 0.0)),
             ("lumps 1 1/2", ("lumps", 1.0, 0.5)),
             ("lumps 1/2 0", ("lumps", 0.5, 0.0)),
             ("lumps 1/2 1/2", ("lumps", 0.5, 0.5)),
             ("lumps 1/4 0", ("lumps", 0.25, 0.0)),
             ("lumps 1/4 1/2", ("lumps", 0.25, 0.5)),
             ("sheet (f -> 0)", ("sheet",))]
    print("k = %g: lift amplitude error against Theodorsen, %%" % a.k)
    print("%-24s" % "wake" + "".join("%9s" % ("N=%d" % n) for n in panels))
    for name, wake in wakes:
        print("%-24s" % name + "".join("%+9.2f" % (100.0 * (abs(lattice_lift(n, a.k, wake)) / ref - 1.0))
                                       for n in panels))


if __name__ == "__main__":
    main()
