#!/usr/bin/env python3
"""10 deg saccade through the packaged FMU (target/fmu/eye.fmu) with fmpy.

Uses the seed pulse-step input written by fmu-build
(target/fmu/saccade_10deg_input.csv) and writes

  target/saccade/saccade_10deg.csv   time, theta, theta_dot, F_t1, F_t2, a1, a2, N1, N2
  target/saccade/saccade_10deg.png   angle, velocity and tendon forces vs time (ms)

then prints peak velocity, duration (5 % of peak velocity) and final angle.

Usage (from the repository root, after `cargo run --release -p fmu-build`
and `scripts/setup-venv.sh`):

  .venv/bin/python scripts/saccade_demo.py [--fmu PATH] [--input PATH] [--out-dir DIR]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "python"))

from reference import saccade_metrics, segments_from_table  # noqa: E402  (single copy of the metrics)

OUTPUTS = ["theta", "theta_dot", "F_t1", "F_t2", "a1", "a2"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fmu", type=Path, default=ROOT / "target" / "fmu" / "eye.fmu")
    ap.add_argument("--input", type=Path,
                    default=ROOT / "target" / "fmu" / "saccade_10deg_input.csv")
    ap.add_argument("--out-dir", type=Path, default=ROOT / "target" / "saccade")
    ap.add_argument("--stop-time", type=float, default=0.5)
    ap.add_argument("--output-interval", type=float, default=1e-3)
    args = ap.parse_args(argv)

    for f in (args.fmu, args.input):
        if not f.is_file():
            print(f"error: {f} not found; run `cargo run --release -p fmu-build` "
                  "from the repository root first", file=sys.stderr)
            return 2

    import numpy as np
    from fmpy import simulate_fmu
    from fmpy.util import read_csv

    signals = read_csv(str(args.input))
    res = simulate_fmu(str(args.fmu), input=signals, output=OUTPUTS,
                       stop_time=args.stop_time, output_interval=args.output_interval)
    t = res["time"]

    # Drive applied on the communication step that starts at each output time
    # (fmpy sets the post-switch value before doStep(t, h) at a switch time).
    seg = segments_from_table(signals["time"], signals["N1"], signals["N2"])
    N1, N2 = seg.sample(t + 1e-12)

    args.out_dir.mkdir(parents=True, exist_ok=True)
    csv_path = args.out_dir / "saccade_10deg.csv"
    cols = ["time"] + OUTPUTS + ["N1", "N2"]
    data = np.column_stack([t] + [res[n] for n in OUTPUTS] + [N1, N2])
    with open(csv_path, "w") as f:          # shortest round-trip float repr
        f.write(",".join(cols) + "\n")
        for row in data:
            f.write(",".join(repr(float(x)) for x in row) + "\n")

    m = saccade_metrics(t, res["theta"], res["theta_dot"])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ms = t * 1e3
    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(7, 8))
    ax[0].plot(ms, res["theta"], "k")
    ax[0].axhline(10.0, color="0.6", ls=":", lw=1)
    ax[0].set_ylabel("eye angle θ (deg)")
    ax[0].set_title("10° pulse-step saccade through eye.fmu (fmpy)")
    ax[1].plot(ms, res["theta_dot"], "k")
    ax[1].axvspan(m["t_start"] * 1e3, m["t_end"] * 1e3, color="0.9")
    ax[1].set_ylabel("velocity θ̇ (deg/s)")
    ax[1].annotate(f"peak {m['peak_velocity']:.1f} deg/s\nduration {m['duration'] * 1e3:.1f} ms",
                   xy=(0.98, 0.95), xycoords="axes fraction", ha="right", va="top")
    ax[2].plot(ms, res["F_t1"], label="F_t1 (agonist)")
    ax[2].plot(ms, res["F_t2"], label="F_t2 (antagonist)")
    ax[2].set_ylabel("tendon force (g)")
    ax[2].set_xlabel("time (ms)")
    ax[2].legend(loc="upper right")
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    png_path = args.out_dir / "saccade_10deg.png"
    fig.savefig(png_path, dpi=120)

    print(f"wrote {csv_path}")
    print(f"wrote {png_path}")
    print(f"peak velocity      {m['peak_velocity']:.2f} deg/s at {m['t_peak'] * 1e3:.1f} ms")
    print(f"duration (5 % Vpk) {m['duration'] * 1e3:.2f} ms "
          f"({m['t_start'] * 1e3:.2f} .. {m['t_end'] * 1e3:.2f} ms)")
    print(f"final angle        {m['final_angle']:.4f} deg at {t[-1]:.3f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
