"""Refit the generator's human law to a measured main sequence, through the FMUs.

  oculomotor-fmu fit --main-sequence my_lab.csv --out my_lab_coefficients.txt

FILE.csv: a header row with ``amplitude`` (deg), ``peak_velocity`` (deg/s) and optionally
``peak_velocity_sd``, ``duration_ms`` (5 % of peak velocity), ``duration_sd``; ``#`` lines are
comments. The package ships the human data the shipped coefficients come from
(oculomotor_fmu/data/human_main_sequence.csv: ``--main-sequence shipped``).

The six coefficients of the human law (generator parameters human_burst_max,
human_burst_saturation, human_width_build, human_width_build_saturation, human_width_slope,
human_width_curvature) are fitted by SciPy's least squares over coupled saccades
(saccade_generator.fmu driving eye.fmu): residuals are the peak velocities and durations minus
the data, each divided by its SD (by 10 % of the mean where a file has no SD column), and the
landing error of saccades of 1 to 50 deg divided by 2 % of the amplitude, so that a refitted
law still lands on target. The fit
starts from the FMU's coefficients (or ``--start FILE``). It prints the coefficients and the
residuals, writes the coefficients as a start-values file (NAME=VALUE lines, for
``--set`` of `oculomotor-fmu saccade|sweep` or, with '=' as a space, fmpy's
``--start-values``) and draws the fitted main sequence against the data (``--plot``).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import human
from .errors import CommandError
from .fmus import FmuFiles
from .master import CoupledSaccade

NAME = "fit"
HELP = "refit the human law's coefficients to a measured main sequence (CSV)"

#: Where the landing error enters the fit (deg), and its scale (fraction of the amplitude).
LANDING_AMPLITUDES = (1.0, 2.0, 3.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0, 50.0)
LANDING_TOLERANCE = 0.02
#: The SD assumed, as a fraction of the mean, when a file has no SD column.
DEFAULT_RELATIVE_SD = 0.10
#: Finite-difference step of the Jacobian, relative: large enough that a width change moves
#: the pulse's switch over the communication grid (human.STEP).
DIFF_STEP = 0.05
#: least_squares' xtol, ftol and gtol.
TOLERANCE = 1e-6


@dataclass
class FitResult:
    coefficients: dict[str, float]
    start: dict[str, float]
    residuals: np.ndarray
    table: list[dict]            # per data amplitude: model and data
    landing: list[dict]          # per landing amplitude
    evaluations: int             # main-sequence evaluations, the Jacobian's included
    seconds: float
    message: str

    @property
    def cost(self) -> float:
        return float(0.5 * np.sum(self.residuals ** 2))


def _sd(values: np.ndarray, sd: np.ndarray | None) -> np.ndarray:
    return sd if sd is not None else DEFAULT_RELATIVE_SD * values


def evaluate(master: CoupledSaccade, data: human.MainSequenceData, coefficients: dict,
             step: float = human.STEP, landing_amplitudes=LANDING_AMPLITUDES
             ) -> tuple[np.ndarray, list[dict], list[dict]]:
    """Residuals of the coefficients against ``data`` (see the module's doc), with the model's
    numbers per data amplitude and per landing amplitude (none: no landing residuals)."""
    amplitudes = sorted(set(map(float, data.amplitude)) | set(landing_amplitudes))
    rows = {row["amplitude"]: row for row in
            human.main_sequence(master, amplitudes, step, law=human.HUMAN_LAW, **coefficients)}
    residuals, table, landing = [], [], []
    vpk_sd = _sd(data.peak_velocity, data.peak_velocity_sd)
    dur_sd = None if data.duration_ms is None else _sd(data.duration_ms, data.duration_sd)
    for k, a in enumerate(map(float, data.amplitude)):
        model = rows[a]
        entry = {"amplitude": a, "peak_velocity": model["peak_velocity"],
                 "peak_velocity_data": float(data.peak_velocity[k]),
                 "peak_velocity_residual": (model["peak_velocity"] - data.peak_velocity[k])
                 / vpk_sd[k]}
        residuals.append(entry["peak_velocity_residual"])
        if dur_sd is not None:
            entry.update(duration_ms=model["duration_ms"],
                         duration_data=float(data.duration_ms[k]),
                         duration_residual=(model["duration_ms"] - data.duration_ms[k])
                         / dur_sd[k])
            residuals.append(entry["duration_residual"])
        table.append(entry)
    for a in landing_amplitudes:
        error = rows[a]["landing"] - a
        landing.append({"amplitude": a, "landing": rows[a]["landing"],
                        "residual": error / (LANDING_TOLERANCE * a)})
        residuals.append(landing[-1]["residual"])
    return np.array(residuals, float), table, landing


def data_points(data: human.MainSequenceData) -> int:
    """How many measured values the fit has: peak velocities and durations."""
    return len(data) * (1 if data.duration_ms is None else 2)


def check_enough(data: human.MainSequenceData) -> None:
    """CommandError when ``data`` has fewer values than the law has coefficients."""
    if data_points(data) < len(human.NAMES):
        raise CommandError(
            f"{data.source}: {data_points(data)} data point(s) (peak velocities and "
            f"durations) for {len(human.NAMES)} coefficients ({', '.join(human.NAMES)}): "
            f"give at least {len(human.NAMES)}")


def fit(master: CoupledSaccade, data: human.MainSequenceData, start: dict[str, float],
        step: float = human.STEP, max_evaluations: int = 200,
        landing_amplitudes=LANDING_AMPLITUDES) -> FitResult:
    """Least-squares fit of the human law's coefficients to ``data`` from ``start``
    (``landing_amplitudes=()``: the data alone, without the landing residuals)."""
    from scipy.optimize import least_squares

    check_enough(data)
    scale = np.array([s for _, _, s, _ in human.COEFFICIENTS])
    low = np.array([b[0] for *_, b in human.COEFFICIENTS])
    high = np.array([b[1] for *_, b in human.COEFFICIENTS])
    x0 = np.clip(np.array([start[n] for n in human.NAMES], float), low, high)
    as_dict = lambda x: dict(zip(human.NAMES, map(float, x)))  # noqa: E731
    started = time.perf_counter()
    residuals_of = lambda x: evaluate(master, data, as_dict(x), step,  # noqa: E731
                                      landing_amplitudes)[0]
    solution = least_squares(residuals_of, x0, x_scale=scale, bounds=(low, high),
                             diff_step=DIFF_STEP, xtol=TOLERANCE, ftol=TOLERANCE,
                             gtol=TOLERANCE, max_nfev=max_evaluations)
    evaluations = int(solution.nfev) + len(x0) * int(solution.njev or 0)
    coefficients = as_dict(solution.x)
    residuals, table, landing = evaluate(master, data, coefficients, step, landing_amplitudes)
    return FitResult(coefficients=coefficients, start=as_dict(x0), residuals=residuals,
                     table=table, landing=landing, evaluations=evaluations,
                     seconds=time.perf_counter() - started, message=str(solution.message))


# ----------------------------------------------------------------------------------------
# Start-values files
# ----------------------------------------------------------------------------------------

def human_law_value(generator_fmu: Path) -> int:
    """The integer value of the generator's ``law`` item ``human``, read from its
    modelDescription.xml."""
    from .parameters import read_parameters
    return dict(read_parameters(generator_fmu, "generator")["law"].items)[human.HUMAN_LAW]


def write_start_values(path: Path, result: FitResult, data_source: str, law_value: int) -> None:
    """The coefficients and ``law`` = human as NAME=VALUE lines with a comment header. The
    law is written as its integer item value (``law_value``): fmpy's ``--start-values`` sets
    an Enumeration from its integer only, and ``--set`` accepts the integer as well as the
    item's name."""
    lines = [
        f"# Human-law coefficients of saccade_generator.fmu fitted to {data_source}",
        f"# by `oculomotor-fmu fit` (cost {result.cost:.4g}, {result.evaluations} evaluations).",
        "# Use: oculomotor-fmu saccade --amplitude 20 $(grep -v '^#' FILE | sed 's/^/--set /')",
        "#      fmpy simulate saccade_generator.fmu --start-values $(grep -v '^#' FILE | tr = ' ')",
        f"# law={law_value} is the item human of the Enumeration law.",
        f"law={law_value}",
    ]
    lines += [f"{name}={value!r}" for name, value in result.coefficients.items()]
    Path(path).write_text("\n".join(lines) + "\n")


def read_start_values(path: Path) -> dict[str, float]:
    """The coefficients of a start-values file as ``write_start_values`` writes it."""
    values = {}
    try:
        raw = Path(path).read_bytes()
    except OSError as e:
        raise CommandError(f"{path}: cannot be read ({e.strerror})") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = raw[:e.start].count(b"\n") + 1
        raise CommandError(f"{path}, line {line}: not UTF-8 text "
                           f"(byte 0x{raw[e.start]:02x})") from None
    for number, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        name, eq, value = line.partition("=")
        if not eq:
            raise CommandError(f"{path}, line {number}: write NAME=VALUE")
        if name.strip() in human.NAMES:
            try:
                values[name.strip()] = float(value)
            except ValueError:
                raise CommandError(f"{path}, line {number}: {value!r} is not a number") from None
    missing = [n for n in human.NAMES if n not in values]
    if missing:
        raise CommandError(f"{path}: no value for {', '.join(missing)}")
    return values


# ----------------------------------------------------------------------------------------
# The plot
# ----------------------------------------------------------------------------------------

PLOT_AMPLITUDES = (1, 2, 3, 5, 7, 10, 15, 20, 25, 30, 35, 40, 45, 50)


def plot_fit(master: CoupledSaccade, data: human.MainSequenceData, result: FitResult,
             path: Path, step: float = human.STEP) -> None:
    """Fitted main sequence (peak velocity and duration, start and fitted coefficients)
    against the data."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 8))
    for coefficients, style, label in ((result.start, dict(color="0.6", ls="--"), "start"),
                                       (result.coefficients, dict(color="C3"), "fitted")):
        rows = human.main_sequence(master, PLOT_AMPLITUDES, step, law=human.HUMAN_LAW, **coefficients)
        amps = [row["amplitude"] for row in rows]
        ax[0].plot(amps, [row["peak_velocity"] for row in rows], label=label, **style)
        ax[1].plot(amps, [row["duration_ms"] for row in rows], label=label, **style)
    human.draw_data(ax, data)
    ax[0].set_title(f"Human law fitted to {Path(data.source).name}")
    ax[0].set_ylabel("peak velocity (deg/s)")
    ax[1].set_ylabel("duration, 5 % of peak velocity (ms)")
    ax[1].set_xlabel("amplitude (deg)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------------------
# The subcommand
# ----------------------------------------------------------------------------------------

def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--main-sequence", required=True, metavar="FILE.csv",
                   help="the measured main sequence (see above); 'shipped' = the package's "
                        "human data")
    p.add_argument("--out", type=Path, default=Path("human_coefficients.txt"),
                   help="start-values file to write (default human_coefficients.txt)")
    p.add_argument("--plot", type=Path, default=Path("fit_main_sequence.png"),
                   help="PNG of the fitted main sequence against the data "
                        "(default fit_main_sequence.png)")
    p.add_argument("--start", type=Path, default=None, metavar="FILE",
                   help="start-values file to start from (default: the FMU's coefficients)")
    p.add_argument("--step", type=float, default=human.STEP,
                   help=f"communication step of the coupled system, s (default {human.STEP:g})")
    p.add_argument("--max-evaluations", type=int, default=200,
                   help="most evaluations of the residuals (each: one saccade per amplitude)")


def run(args) -> int:
    path = human.SHIPPED_DATA if args.main_sequence == "shipped" else Path(args.main_sequence)
    try:
        data = human.read_main_sequence(path)
    except human.MainSequenceError as e:
        raise CommandError(str(e)) from None
    check_enough(data)
    fmus = FmuFiles.at(args.fmu_dir)
    start = (read_start_values(args.start) if args.start
             else human.shipped_coefficients(fmus.generator))
    master = CoupledSaccade(fmus)
    try:
        result = fit(master, data, start, args.step, args.max_evaluations)
        write_start_values(args.out, result, str(path), human_law_value(fmus.generator))
        plot_fit(master, data, result, args.plot, args.step)
    finally:
        master.close()
    print(f"fitted {len(human.NAMES)} coefficients to {len(data)} amplitudes of {path} "
          f"through the FMUs: {result.evaluations} evaluations, {result.seconds:.1f} s "
          f"({result.message})")
    units = {name: unit for name, unit, *_ in human.COEFFICIENTS}
    for name, value in result.coefficients.items():
        print(f"  {name:28} {value:12.6g} {units[name]:6} (start {result.start[name]:.6g})")
    print("residuals (model - data) / SD:")
    for e in result.table:
        line = (f"  {e['amplitude']:4g} deg: peak velocity {e['peak_velocity']:6.1f} deg/s "
                f"(data {e['peak_velocity_data']:6.1f}) {e['peak_velocity_residual']:+6.2f}")
        if "duration_ms" in e:
            line += (f"; duration {e['duration_ms']:6.1f} ms (data {e['duration_data']:6.1f}) "
                     f"{e['duration_residual']:+6.2f}")
        print(line)
    print("landing (eye angle where the saccade ends):")
    print("  " + ", ".join(f"{e['amplitude']:g}: {100 * (e['landing'] / e['amplitude'] - 1):+.1f} %"
                           for e in result.landing))
    print(f"cost {result.cost:.4g}; wrote {args.out} and {args.plot}")
    return 0
