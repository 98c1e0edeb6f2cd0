#!/usr/bin/env python3
"""A coupled saccade: the generator FMU driving the eye FMU, as target/fmu/saccade.ssp, run
with fmpy's SSP runner.

The amplitude (deg, default 10; negative = towards muscle 2) is the generator's parameter; the
plant's activation time constants are the ones the generator calculates for it (see
scripts/saccade_system.py). Writes

  target/saccade/saccade_<A>deg.csv   time, theta, theta_dot, F_t1, F_t2, a1, a2, N1, N2
  target/saccade/saccade_<A>deg.png   angle, velocity and tendon forces vs time (ms)

then prints peak velocity, duration (5 % of peak velocity) and final angle.

Usage (from the repository root, after `cargo run --release -p fmu-build` and
`scripts/setup-venv.sh`; scripts/demo.sh does both):

  .venv/bin/python scripts/saccade_demo.py [AMPLITUDE] [--pulse-max GF] [--antagonist-floor]
      [--step SECONDS] [--stop-time SECONDS] [--ssp PATH] [--out-dir DIR]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests" / "python"))

import saccade_system as ss  # noqa: E402
from reference import saccade_metrics  # noqa: E402  (single copy of the metrics)

COLUMNS = ["theta", "theta_dot", "F_t1", "F_t2", "a1", "a2"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("amplitude", type=float, nargs="?", default=10.0,
                    help="saccade amplitude in deg (default 10; negative: towards muscle 2)")
    ap.add_argument("--pulse-max", type=float, default=0.0,
                    help="cap on the agonist pulse height, gf (default 0 = the seed's law)")
    ap.add_argument("--antagonist-floor", action="store_true",
                    help="floor the antagonist step at 0 gf (matters above 27.8 deg)")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step, s")
    ap.add_argument("--stop-time", type=float, default=0.5)
    ap.add_argument("--ssp", type=Path, default=ss.SSP_FILE)
    ap.add_argument("--out-dir", type=Path, default=ss.ROOT / "target" / "saccade")
    args = ap.parse_args(argv)

    if not args.ssp.is_file():
        print(f"error: {args.ssp} not found; {ss.BUILD_HINT}", file=sys.stderr)
        return 2
    if not -50.0 <= args.amplitude <= 50.0:
        print("error: the generator takes amplitudes in [-50, 50] deg", file=sys.stderr)
        return 2

    import numpy as np

    options = {"pulse_max": args.pulse_max, "antagonist_floor": args.antagonist_floor}
    r = ss.simulate_ssp_saccade(args.amplitude, step_size=args.step, stop_time=args.stop_time,
                                ssp=args.ssp, **options)
    t = r["time"]
    taus = ss.generator_values(args.amplitude, **options)

    label = f"{args.amplitude:g}deg"
    args.out_dir.mkdir(parents=True, exist_ok=True)
    csv_path = args.out_dir / f"saccade_{label}.csv"
    # eye.N1/N2: the drive the plant receives on the step that starts at each row's time
    data = np.column_stack([t] + [r[n] for n in COLUMNS] + [r["eye.N1"], r["eye.N2"]])
    with open(csv_path, "w") as f:          # shortest round-trip float repr
        f.write(",".join(["time"] + COLUMNS + ["N1", "N2"]) + "\n")
        for row in data:
            f.write(",".join(repr(float(x)) for x in row) + "\n")

    m = saccade_metrics(t, r["theta"], r["theta_dot"])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ms = t * 1e3
    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(7, 8))
    ax[0].plot(ms, r["theta"], "k")
    ax[0].axhline(args.amplitude, color="0.6", ls=":", lw=1)
    ax[0].set_ylabel("eye angle θ (deg)")
    ax[0].set_title(f"{args.amplitude:g}° coupled saccade: saccade_generator.fmu → eye.fmu "
                    "(saccade.ssp, fmpy)")
    ax[1].plot(ms, r["theta_dot"], "k")
    ax[1].axvspan(m["t_start"] * 1e3, m["t_end"] * 1e3, color="0.9")
    ax[1].set_ylabel("velocity θ̇ (deg/s)")
    ax[1].annotate(f"peak {m['peak_velocity']:.1f} deg/s\nduration {m['duration'] * 1e3:.1f} ms",
                   xy=(0.98, 0.95), xycoords="axes fraction", ha="right", va="top")
    ax[2].plot(ms, r["F_t1"], label="F_t1 (muscle 1)")
    ax[2].plot(ms, r["F_t2"], label="F_t2 (muscle 2)")
    ax[2].set_ylabel("tendon force (g)")
    ax[2].set_xlabel("time (ms)")
    ax[2].legend(loc="upper right")
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    png_path = args.out_dir / f"saccade_{label}.png"
    fig.savefig(png_path, dpi=120)

    print(f"wrote {csv_path}")
    print(f"wrote {png_path}")
    print("plant time constants from the generator: " +
          ", ".join(f"{k} = {v * 1e3:.2f} ms" for k, v in taus.items()))
    print(f"peak velocity      {m['peak_velocity']:.2f} deg/s at {m['t_peak'] * 1e3:.1f} ms")
    print(f"duration (5 % Vpk) {m['duration'] * 1e3:.2f} ms "
          f"({m['t_start'] * 1e3:.2f} .. {m['t_end'] * 1e3:.2f} ms)")
    print(f"final angle        {m['final_angle']:.4f} deg at {t[-1]:.3f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
