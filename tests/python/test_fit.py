"""`oculomotor-fmu fit --main-sequence FILE.csv` (python/oculomotor_fmu/fit.py) through the
packaged FMUs: the shipped data reproduce the shipped coefficients, a synthetic main sequence
made from known coefficients gives them back, the start-values file it writes is accepted by
the generator, and bad files are refused with a clear message."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from conftest import FMU_DIR


def run_cli(*args) -> int:
    from oculomotor_fmu.cli import main
    return main([*args, "--fmu-dir", str(FMU_DIR)])


def coefficients_of(path: Path) -> dict[str, str]:
    return dict(line.split("=", 1) for line in path.read_text().splitlines()
                if line and not line.startswith("#"))


#: The start of the shipped-data fit: every coefficient 10 % off the shipped one.
START_OFF = (0.9, 1.1, 1.1, 0.9, 1.1, 0.9)
#: Function evaluations allowed to that fit (each Jacobian costs 6 more): a full fit
#: converges in 86 evaluations, ~30 s; 8 (56 with the Jacobians, ~20 s) get within 2.3 %
#: (human_width_curvature, the least determined) and 0.3 % of the shipped cost.
SHIPPED_FIT_EVALUATIONS = 8


def shipped_values(generator_fmu: Path) -> dict[str, float]:
    """The human_* start values of modelDescription.xml, read with fmpy (not the package)."""
    from fmpy import read_model_description
    return {v.name: float(v.start)
            for v in read_model_description(str(generator_fmu)).modelVariables
            if v.name.startswith("human_")}


@pytest.fixture(scope="module")
def shipped_fit(tmp_path_factory, fmus):
    """The fit of the shipped data, as a user runs it, from a start-values file with every
    coefficient 10 % off the shipped one (``--start``)."""
    out = tmp_path_factory.mktemp("fit")
    shipped = shipped_values(fmus.generator)
    (out / "start.txt").write_text("".join(
        f"{name}={value * off!r}\n" for (name, value), off in zip(shipped.items(),
                                                                  START_OFF)))
    status = run_cli("fit", "--main-sequence", "shipped", "--out", str(out / "c.txt"),
                     "--plot", str(out / "fit.png"), "--start", str(out / "start.txt"),
                     "--max-evaluations", str(SHIPPED_FIT_EVALUATIONS))
    return status, out


def test_shipped_data_reproduce_the_shipped_coefficients(shipped_fit, fmus, capsys):
    """From 10 % off, the fit of the shipped data comes back to the shipped coefficients
    within 3 % each, and to their cost within 1 %."""
    from oculomotor_fmu import fit, human
    from oculomotor_fmu.master import CoupledSaccade
    status, out = shipped_fit
    assert status == 0
    written = coefficients_of(out / "c.txt")
    # the law as the integer of its item human (what fmpy's --start-values can set)
    assert written.pop("law") == "2"
    shipped = shipped_values(fmus.generator)
    assert sorted(written) == sorted(shipped)
    start = coefficients_of(out / "start.txt")
    for name, value in written.items():
        assert abs(float(start[name]) / shipped[name] - 1) == pytest.approx(0.1)
        assert float(value) == pytest.approx(shipped[name], rel=0.03), name
    master = CoupledSaccade(fmus)
    try:
        data = human.read_main_sequence(human.SHIPPED_DATA)
        cost = {k: 0.5 * np.sum(fit.evaluate(master, data, c)[0] ** 2) for k, c in
                (("shipped", shipped), ("start", {n: float(v) for n, v in start.items()}),
                 ("fitted", {n: float(v) for n, v in written.items()}))}
    finally:
        master.close()
    print(f"\ncost of the shipped data: {cost}")
    assert cost["start"] > 1.5 * cost["shipped"]
    assert cost["fitted"] == pytest.approx(cost["shipped"], rel=0.01)


def test_fit_draws_the_fitted_main_sequence(shipped_fit):
    _, out = shipped_fit
    data = (out / "fit.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_the_start_values_file_is_accepted_by_the_generator(shipped_fit, capsys):
    """The written file used literally, as its header and docs/human-saccades.md say: each
    line as --set of `oculomotor-fmu saccade`, and through fmpy's command line
    (`fmpy simulate saccade_generator.fmu --start-values $(grep -v '^#' FILE | tr = ' ')`)."""
    import shlex
    import subprocess
    import sys
    _, out = shipped_fit
    path = out / "c.txt"
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    args = [x for line in lines for x in ("--set", line)]
    assert run_cli("saccade", "--amplitude", "10", *args, "--out-dir", str(out)) == 0
    fmpy = Path(sys.executable).with_name("fmpy")
    command = (f"{shlex.quote(str(fmpy))} simulate "
               f"{shlex.quote(str(FMU_DIR / 'saccade_generator.fmu'))} "
               f"--start-values $(grep -v '^#' {shlex.quote(str(path))} | tr = ' ') amplitude 10 "
               f"--stop-time 0.1 --output-variables pulse_height "
               f"--output-file {shlex.quote(str(out / 'fmpy.csv'))}")
    done = subprocess.run(["bash", "-c", command], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    result = np.genfromtxt(out / "fmpy.csv", delimiter=",", names=True)
    values = {k: float(v) for k, v in coefficients_of(path).items() if k != "law"}
    # the human pulse of 10 deg (the seed's would be 55 + 11 * 10 = 165 gf)
    burst = values["human_burst_max"] * (1 - np.exp(-10.0 / values["human_burst_saturation"]))
    assert result["pulse_height"][0] == pytest.approx(20.6 + burst, rel=1e-12)


def write_csv(path: Path, header: str, rows) -> Path:
    path.write_text(header + "\n" + "\n".join(",".join(map(str, r)) for r in rows) + "\n")
    return path


def test_synthetic_main_sequence_gives_back_its_coefficients(fmus, tmp_path):
    """Data made through the FMUs from known coefficients (the shipped ones), fitted from a
    start 10 % off: every coefficient comes back within 5 %, the fit is as good as the known
    coefficients, and the law itself, its pulse height and width at every amplitude (read
    from the generator FMU), within 1 % and 0.5 ms."""
    from oculomotor_fmu import fit, human
    from oculomotor_fmu.master import CoupledSaccade, generator_values

    master = CoupledSaccade(fmus)
    try:
        known = human.shipped_coefficients(fmus.generator)
        amplitudes = [5, 10, 20, 30, 40, 50]
        rows = human.main_sequence(master, amplitudes, law="human", **known)
        path = write_csv(tmp_path / "synthetic.csv",
                         "amplitude,peak_velocity,peak_velocity_sd,duration_ms,duration_sd",
                         [(r["amplitude"], r["peak_velocity"], 0.02 * r["peak_velocity"],
                           r["duration_ms"], 0.02 * r["duration_ms"]) for r in rows])
        data = human.read_main_sequence(path)
        off = (0.9, 1.1, 1.1, 0.9, 1.1, 0.9)
        start = {name: known[name] * f for name, f in zip(human.NAMES, off)}
        result = fit.fit(master, data, start)
        cost_of_known = 0.5 * np.sum(fit.evaluate(master, data, known)[0] ** 2)
    finally:
        master.close()
    print(f"\nrefit of synthetic data: {result.evaluations} evaluations, {result.seconds:.1f} s, "
          f"cost {result.cost:.3g} (known coefficients: {cost_of_known:.3g})")
    for name in human.NAMES:
        print(f"  {name}: known {known[name]:.6g}, start {start[name]:.6g}, "
              f"fitted {result.coefficients[name]:.6g}")
    for name in human.NAMES:
        assert result.coefficients[name] == pytest.approx(known[name], rel=0.05), name
    assert result.cost < cost_of_known + 0.1
    pulse = ["pulse_height", "pulse_duration"]
    for a in (1, 2, 5, 10, 20, 30, 40, 50):
        want = generator_values(fmus.generator, a, pulse, law="human", **known)
        got = generator_values(fmus.generator, a, pulse, law="human", **result.coefficients)
        assert got["pulse_height"] == pytest.approx(want["pulse_height"], rel=0.01), a
        assert abs(got["pulse_duration"] - want["pulse_duration"]) < 0.5e-3, a


@pytest.mark.parametrize("header, rows, message", [
    ("amplitude,duration_ms", [(5, 40)] * 6, "missing column(s) peak_velocity"),
    ("amplitude,peak_velocity,peak_velocity_sd", [(5, 213, 29), (15, "fast", 50)] + [(20, 1, 1)] * 4,
     "peak_velocity = 'fast' is not a number"),
    ("amplitude,peak_velocity", [(5, 213), (15, 352), (20, 393), (30, 455), (40, 502)],
     "5 data point(s) (peak velocities and durations) for 6 coefficients"),
    ("amplitude,peak_velocity,speed", [(5, 213, 1)] * 6, "unknown column(s) speed"),
    ("amplitude,peak_velocity", [(0, 213)] + [(10, 300)] * 5, "outside (0, 50] deg"),
    ("amplitude,peak_velocity,peak_velocity_sd", [(5, 213, 0)] * 6, "must be positive"),
    ("amplitude,peak_velocity,duration_sd", [(5, 213, 3)] * 6, "needs a duration_ms column"),
])
def test_bad_files_are_refused_clearly(tmp_path, capsys, header, rows, message):
    path = write_csv(tmp_path / "bad.csv", header, rows)
    assert run_cli("fit", "--main-sequence", str(path), "--out", str(tmp_path / "c.txt"),
                   "--plot", str(tmp_path / "p.png")) == 2
    err = capsys.readouterr().err
    assert "oculomotor-fmu fit: error:" in err and message in err and str(path) in err, err
    assert not (tmp_path / "c.txt").exists()


def test_a_file_that_is_not_utf8_is_refused_clearly(tmp_path, capsys):
    """A Latin-1 file (a degree sign in a comment, as a spreadsheet may save it)."""
    path = tmp_path / "latin1.csv"
    path.write_bytes("# peak velocity in \u00b0/s\namplitude,peak_velocity\n".encode("latin-1")
                     + b"".join(b"%d,%d\n" % (a, 200 + a) for a in (5, 10, 15, 20, 30, 40)))
    assert run_cli("fit", "--main-sequence", str(path), "--out", str(tmp_path / "c.txt"),
                   "--plot", str(tmp_path / "p.png")) == 2
    err = capsys.readouterr().err
    assert "oculomotor-fmu fit: error:" in err and str(path) in err, err
    assert "not UTF-8 text" in err and "line 1" in err and "Traceback" not in err, err
    assert not (tmp_path / "c.txt").exists()


def test_a_repeated_amplitude_is_refused_clearly(tmp_path, capsys):
    """Six rows at 5 deg are one amplitude, not six points: refused, naming the lines."""
    path = write_csv(tmp_path / "same.csv", "amplitude,peak_velocity,duration_ms",
                     [(5, 200 + k, 38) for k in range(6)])
    assert run_cli("fit", "--main-sequence", str(path), "--out", str(tmp_path / "c.txt"),
                   "--plot", str(tmp_path / "p.png")) == 2
    err = capsys.readouterr().err
    assert "oculomotor-fmu fit: error:" in err and str(path) in err, err
    assert "amplitude 5 deg is on lines 2, 3, 4, 5, 6, 7" in err, err
    assert not (tmp_path / "c.txt").exists()


def test_three_amplitudes_with_durations_are_enough_points(tmp_path, capsys):
    """Points are values: 3 amplitudes with peak velocity and duration give 6 (the check
    passes and the fit runs; --max-evaluations 1 keeps it short)."""
    path = write_csv(tmp_path / "three.csv", "amplitude,peak_velocity,duration_ms",
                     [(5, 213, 38), (20, 393, 80), (40, 502, 130)])
    assert run_cli("fit", "--main-sequence", str(path), "--out", str(tmp_path / "c.txt"),
                   "--plot", str(tmp_path / "p.png"), "--max-evaluations", "1") == 0
    assert "fitted 6 coefficients to 3 amplitudes" in capsys.readouterr().out


def test_missing_file_is_refused(tmp_path, capsys):
    assert run_cli("fit", "--main-sequence", str(tmp_path / "none.csv")) == 2
    assert "cannot be read" in capsys.readouterr().err


@pytest.mark.parametrize("content, message", [
    (None, "cannot be read"),
    ("human_burst_max=371\u00b0\n".encode("latin-1"), "line 1: not UTF-8 text"),
])
def test_a_bad_start_file_is_refused_clearly(tmp_path, capsys, content, message):
    """--start FILE: a missing file or one that is not UTF-8 (no traceback)."""
    path = tmp_path / "start.txt"
    if content is not None:
        path.write_bytes(content)
    assert run_cli("fit", "--main-sequence", "shipped", "--start", str(path),
                   "--out", str(tmp_path / "c.txt"), "--plot", str(tmp_path / "p.png")) == 2
    err = capsys.readouterr().err
    assert "oculomotor-fmu fit: error:" in err and str(path) in err and message in err, err
    assert not (tmp_path / "c.txt").exists()
