"""The generator's human law (``law = human``) through the FMUs: its coefficients, its main
sequence (peak velocity, duration, skewness, landing), the shipped human data, and the figures
that compare it with the seed's law.

The law (saccade-generator/src/pulse_step.rs, docs/human-saccades.md), with ``a = |A|``, the
burst's saturation ``S(a) = 1 - exp(-a / human_burst_saturation)`` and the width's build-up
``W(a) = 1 - exp(-a / human_width_build_saturation)``: agonist pulse
``N0 + human_burst_max * S(a)`` gf for ``human_width_build * W(a) + human_width_slope * a +
human_width_curvature * a**2`` s; antagonist pause for that plus 6 ms S(a); a step that holds
the eye on target (3.19 gf/deg, the nominal plant's static gain); agonist activation 12 ms.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .master import CoupledSaccade
from .metrics import saccade_metrics
from .plotting import PngWriter

#: The fitted coefficients: generator parameter name, unit, a typical change (the fit's scale)
#: and the bounds the fit keeps them in.
COEFFICIENTS = (
    ("human_burst_max", "gf", 20.0, (0.0, 2000.0)),
    ("human_burst_saturation", "deg", 2.0, (0.5, 200.0)),
    ("human_width_build", "s", 2e-3, (0.0, 0.2)),
    ("human_width_build_saturation", "deg", 1.0, (0.2, 50.0)),
    ("human_width_slope", "s/deg", 2e-4, (0.0, 0.02)),
    ("human_width_curvature", "s/deg2", 1e-5, (0.0, 1e-3)),
)
NAMES = tuple(name for name, *_ in COEFFICIENTS)

#: The generator's ``law`` items.
HUMAN_LAW = "human"
SEED_LAW = "seed"

#: The human data shipped with the package (the fit's default data; sources in its header).
SHIPPED_DATA = Path(__file__).resolve().parent / "data" / "human_main_sequence.csv"

#: Onset of every saccade here, s, and how long each is simulated: a 50 deg saccade of the
#: human law is over by 0.22 s.
ONSET = 0.05
STOP_TIME = 0.3
#: Communication step of the coupled system, s: the pulse's switches fall on the next point of
#: this grid, so widths are resolved to 0.1 ms.
STEP = 1e-4


def shipped_coefficients(generator_fmu: Path) -> dict[str, float]:
    """The coefficients the generator FMU ships: the start values in its modelDescription."""
    from fmpy import read_model_description

    starts = {v.name: v.start for v in read_model_description(str(generator_fmu)).modelVariables}
    return {name: float(starts[name]) for name in NAMES}


def simulate(master: CoupledSaccade, amplitude: float, stop_time: float = STOP_TIME,
             step: float = STEP, **options) -> np.ndarray:
    """One coupled saccade through the master's generator and eye instances, communication
    points every ``step`` s plus the pulse's own switch times (read from the generator's
    calculated parameters): the pulse and the pause then last exactly as long as the law says,
    not as long as the next communication point, so main-sequence numbers change smoothly
    with the coefficients (what the fit needs) and do not depend on the grid. ``options`` are
    generator parameters (onset default ONSET). A record array: time and the eye's outputs."""
    from .master import FmuError

    generator, eye = master.generator, master.eye
    drives, inputs = generator.refs(["N1", "N2"]), eye.refs(["N1", "N2"])
    outputs = eye.refs(master.outputs)
    try:
        generator.start({"amplitude": float(amplitude), "onset": ONSET, **options})
        taus = dict(zip(master.time_constants, generator.get(master.time_constants)))
        onset, pulse, pause = generator.get(["onset", "pulse_duration", "pause_duration"])
        eye.start(taus)
        n = int(round(stop_time / step))
        switches = [t for t in (onset, onset + pulse, onset + pause) if 0.0 < t < stop_time]
        grid = np.union1d(np.arange(n + 1) * step, switches)
        rows = np.empty((len(grid), 1 + len(outputs)))
        rows[0] = [grid[0], *eye.fmu.getReal(outputs)]
        for k in range(1, len(grid)):
            t, h = grid[k - 1], grid[k] - grid[k - 1]
            eye.fmu.setReal(inputs, generator.fmu.getReal(drives))
            generator.fmu.doStep(t, h)
            eye.fmu.doStep(t, h)
            rows[k] = [grid[k], *eye.fmu.getReal(outputs)]
        generator.fmu.terminate()
        eye.fmu.terminate()
    except Exception as e:
        raise FmuError("; ".join([str(e), *generator.logged(), *eye.logged()])) from e
    return np.rec.fromarrays(rows.T, names=["time", *master.outputs])


def run_human(master: CoupledSaccade, amplitude: float, coefficients: dict | None = None,
              stop_time: float = STOP_TIME, step: float = STEP):
    """One coupled saccade with the human law (``coefficients``: generator parameters by name,
    default the FMU's), as ``simulate`` runs it."""
    return simulate(master, amplitude, stop_time, step, law=HUMAN_LAW, **(coefficients or {}))


def landing(r, metrics: dict) -> float:
    """The eye angle at the end of the saccade (where the speed falls below 5 % of its peak),
    deg, interpolated between samples."""
    return float(np.interp(metrics["t_end"], r["time"], r["theta"]))


def measure(r) -> dict:
    """The main-sequence numbers of one saccade: peak velocity (deg/s, signed), duration (ms),
    skewness, landing angle (deg), angle at the end of the run (deg), overshoot (deg)."""
    m = saccade_metrics(r["time"], r["theta"], r["theta_dot"])
    return {"peak_velocity": m["peak_velocity"], "duration_ms": m["duration"] * 1e3,
            "skewness": m["skewness"], "landing": landing(r, m),
            "theta_end_of_run": float(r["theta"][-1]), "overshoot": m["overshoot"]}


def main_sequence(master: CoupledSaccade, amplitudes, step: float = STEP,
                  stop_time: float = STOP_TIME, **options) -> list[dict]:
    """``measure`` of one saccade per amplitude, with the generator parameters ``options``
    (e.g. ``law=HUMAN_LAW`` and coefficients); each row also holds its ``amplitude``."""
    return [{"amplitude": float(a), **measure(simulate(master, a, stop_time, step, **options))}
            for a in amplitudes]


def linear_fit(x, y) -> tuple[float, float, float]:
    """Least-squares line y = slope x + intercept: (slope, intercept, R^2)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (slope * x + intercept)
    r2 = 1.0 - float(np.sum(residual ** 2) / np.sum((y - y.mean()) ** 2))
    return float(slope), float(intercept), r2


# ----------------------------------------------------------------------------------------
# The human data
# ----------------------------------------------------------------------------------------

class MainSequenceError(ValueError):
    """A main-sequence file that cannot be used; the message says why and where."""


REQUIRED_COLUMNS = ("amplitude", "peak_velocity")
OPTIONAL_COLUMNS = ("peak_velocity_sd", "duration_ms", "duration_sd")


@dataclass(frozen=True)
class MainSequenceData:
    """Measured main sequence: per amplitude (deg) the mean peak velocity (deg/s) and
    optionally its SD, the mean duration (ms) and its SD (None where a column is absent)."""

    source: str
    amplitude: np.ndarray
    peak_velocity: np.ndarray
    peak_velocity_sd: np.ndarray | None = None
    duration_ms: np.ndarray | None = None
    duration_sd: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.amplitude)


def read_main_sequence(path: Path) -> MainSequenceData:
    """Reads a CSV with a header row (columns ``amplitude``, ``peak_velocity``, optional
    ``peak_velocity_sd``, ``duration_ms``, ``duration_sd``; any order; lines starting with
    ``#`` are comments). MainSequenceError for a missing or unknown column, a value that is
    not a finite number, an amplitude outside (0, 50] deg or on more than one row, an SD that
    is not positive, a duration SD without durations, text that is not UTF-8, or no data
    rows."""
    import csv

    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise MainSequenceError(f"{path}: cannot be read ({e.strerror})") from None
    try:
        text = raw.decode("utf-8-sig")      # a spreadsheet's byte-order mark is fine
    except UnicodeDecodeError as e:
        line = raw[:e.start].count(b"\n") + 1
        raise MainSequenceError(
            f"{path}, line {line}: not UTF-8 text (byte 0x{raw[e.start]:02x}); save the "
            "file as UTF-8 (or plain ASCII) CSV") from None
    lines = [(k + 1, line) for k, line in enumerate(text.splitlines())
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise MainSequenceError(f"{path}: no header row (columns {', '.join(REQUIRED_COLUMNS)})")
    rows = list(csv.reader([line for _, line in lines]))
    header = [h.strip() for h in rows[0]]
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        raise MainSequenceError(
            f"{path}: missing column(s) {', '.join(missing)} (the header has "
            f"{', '.join(header)}; needed: {', '.join(REQUIRED_COLUMNS)}, optional: "
            f"{', '.join(OPTIONAL_COLUMNS)})")
    unknown = [c for c in header if c not in REQUIRED_COLUMNS + OPTIONAL_COLUMNS]
    if unknown:
        raise MainSequenceError(f"{path}: unknown column(s) {', '.join(unknown)} (known: "
                                f"{', '.join(REQUIRED_COLUMNS + OPTIONAL_COLUMNS)})")
    if "duration_sd" in header and "duration_ms" not in header:
        raise MainSequenceError(f"{path}: a duration_sd column needs a duration_ms column")
    columns: dict[str, list[float]] = {c: [] for c in header}
    for (line_number, _), row in zip(lines[1:], rows[1:]):
        if len(row) != len(header):
            raise MainSequenceError(f"{path}, line {line_number}: {len(row)} values for "
                                    f"{len(header)} columns")
        for column, text_value in zip(header, row):
            try:
                value = float(text_value)
            except ValueError:
                value = float("nan")
            if not np.isfinite(value):
                raise MainSequenceError(f"{path}, line {line_number}: {column} = "
                                        f"{text_value.strip()!r} is not a number")
            columns[column].append(value)
    if not columns["amplitude"]:
        raise MainSequenceError(f"{path}: no data rows")
    data = {c: np.array(v) for c, v in columns.items()}
    bad = data["amplitude"][(data["amplitude"] <= 0) | (data["amplitude"] > 50)]
    if bad.size:
        raise MainSequenceError(f"{path}: amplitude {bad[0]:g} deg is outside (0, 50] deg "
                                "(the generator's range; a negative saccade is the mirror)")
    for c in ("peak_velocity_sd", "duration_sd", "peak_velocity", "duration_ms"):
        if c in data and np.any(data[c] <= 0):
            raise MainSequenceError(f"{path}: {c} must be positive")
    # one row per amplitude: rows repeating one are not independent points of the fit
    numbers = [n for n, _ in lines[1:]]
    for a in np.unique(data["amplitude"]):
        on = [numbers[k] for k in np.flatnonzero(data["amplitude"] == a)]
        if len(on) > 1:
            raise MainSequenceError(
                f"{path}: amplitude {a:g} deg is on lines {', '.join(map(str, on))}: give one "
                "row per amplitude (the mean and SD of its saccades)")
    return MainSequenceData(source=str(path), **data)


# ----------------------------------------------------------------------------------------
# Figures of the human law (written by `oculomotor-fmu figures`)
# ----------------------------------------------------------------------------------------

FIGURE_AMPLITUDES = list(range(1, 51))
PROFILE_AMPLITUDES = (5, 10, 20, 40)
#: Collewijn et al. 1988 (coil): skewness about 0.45 up to 10 deg, about 0.20 at 50 deg.
HUMAN_SKEWNESS = ((1.0, 10.0, 0.45), (50.0, 50.0, 0.20))


def compute_figures(master: CoupledSaccade, step: float = STEP) -> tuple[dict, dict]:
    """The numbers behind the human-law figures (main sequences of both laws over 1..50 deg,
    the human law's velocity profiles) and the traces to plot."""
    numbers = {"human": main_sequence(master, FIGURE_AMPLITUDES, step, law=HUMAN_LAW),
               "seed": main_sequence(master, FIGURE_AMPLITUDES, step, law=SEED_LAW)}
    traces = {a: run_human(master, a, step=step) for a in PROFILE_AMPLITUDES}
    return numbers, traces


def plot_figures(numbers: dict, traces: dict, out_dir: Path,
                 data: MainSequenceData | None = None) -> list[Path]:
    """Writes human_main_sequence.png, human_skewness.png, human_velocity_profiles.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = data or read_main_sequence(SHIPPED_DATA)
    png = PngWriter(out_dir)
    save = png.save

    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 8))
    for law, style, label in (("seed", dict(color="k", ls="--"), "seed law 55 + 11A gf"),
                              ("human", dict(color="C3"), "human law (fitted)")):
        amps = [row["amplitude"] for row in numbers[law]]
        ax[0].plot(amps, [row["peak_velocity"] for row in numbers[law]], label=label, **style)
        ax[1].plot(amps, [row["duration_ms"] for row in numbers[law]], label=label, **style)
    draw_data(ax, data)
    ax[0].set_ylabel("peak velocity (deg/s)")
    ax[0].set_title("Main sequence through the FMUs: seed and human laws")
    ax[1].set_ylabel("duration, 5 % of peak velocity (ms)")
    ax[1].set_xlabel("amplitude (deg)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(loc="upper left", fontsize=8)
    save(fig, "human_main_sequence.png")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for law, style, label in (("seed", dict(color="k", ls="--"), "seed law"),
                              ("human", dict(color="C3"), "human law")):
        ax.plot([row["amplitude"] for row in numbers[law]],
                [row["skewness"] for row in numbers[law]], label=label, **style)
    ax.plot([1, 10], [0.45, 0.45], color="C2", lw=6, alpha=0.4,
            label="human: about 0.45 up to 10°, 0.20 at 50° (Collewijn et al. 1988)")
    ax.plot([50], [0.20], "o", color="C2", alpha=0.6, ms=10)
    ax.set_xlabel("amplitude (deg)")
    ax.set_ylabel("skewness (time to peak / duration)")
    ax.set_ylim(0, 0.6)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "human_skewness.png")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for a, r in traces.items():
        ax.plot((r["time"] - ONSET) * 1e3, r["theta_dot"], label=f"{a:g}°")
    ax.set_xlim(-5, 170)
    ax.set_xlabel("time from the pulse onset (ms)")
    ax.set_ylabel("θ̇ (deg/s)")
    ax.set_title("Velocity profiles of the human law")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, "human_velocity_profiles.png")
    return png.written


def draw_data(ax, data: MainSequenceData) -> None:
    """The measured means +- SD on the peak-velocity (ax[0]) and duration (ax[1]) axes."""
    ax[0].errorbar(data.amplitude, data.peak_velocity,
                   yerr=data.peak_velocity_sd, fmt="o", color="C2", capsize=4,
                   label="human mean ± SD" if data.peak_velocity_sd is not None else "human")
    if data.duration_ms is not None:
        ax[1].errorbar(data.amplitude, data.duration_ms, yerr=data.duration_sd, fmt="o",
                       color="C2", capsize=4, label="human mean ± SD")
    else:
        amps = np.linspace(1, 50, 50)
        ax[1].fill_between(amps, 2.2 * amps + 21, 2.7 * amps + 23, color="C2", alpha=0.25,
                           label="2.2A + 21 … 2.7A + 23 ms (second-hand lines, a bracket)")
