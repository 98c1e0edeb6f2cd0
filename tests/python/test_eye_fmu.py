"""Tests of the packaged FMU target/fmu/eye.fmu, run through fmpy exactly as a
user would (API and command line), against the independent SciPy reference
in reference.py (docs/model.md sections 2, 4, 5, 6)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import reference as ref

OUTPUTS = ["theta", "theta_dot", "F_t1", "F_t2", "a1", "a2"]
STOP = 0.5
DT = 1e-3

# Tolerances FMU (RK4, 10 us substeps) vs. reference (Radau, rtol 1e-11).
# The reference agrees with DOP853 at rtol 1e-13 to < 1e-11 in every state.
# A Python RK4 with the FMU's scheme (ZOH per 1 ms step, 100 substeps) differs
# from the reference by at most: theta 1.6e-8 deg, theta_dot 1.8e-6 deg/s,
# F_t 1.0e-7 g, a 2e-10 g.  The tolerances leave a margin of 50..500 over
# that, but are far below any modelling error (a 1-substep shift of the
# input switch alone changes theta by ~1e-3 deg, F_t by ~1e-2 g).
TOL = {
    "theta": 1e-6,      # deg   (brief)
    "theta_dot": 1e-4,  # deg/s (brief)
    "F_t1": 1e-5,       # g: F_t = Kt (s - theta) + const, Kt = 2.5 g/deg;
    "F_t2": 1e-5,       #    node errors ~4e-8 deg-eq -> ~1e-7 g
    "a1": 1e-7,         # g: linear first-order filters, RK4 error ~1e-10 g
    "a2": 1e-7,
}


# --------------------------------------------------------------------------
# helpers / shared results
# --------------------------------------------------------------------------

def simulate(fmu_path, **kw):
    from fmpy import simulate_fmu
    kw.setdefault("output", OUTPUTS)
    return simulate_fmu(str(fmu_path), **kw)


def mirrored_input(signals):
    """Input of the -A saccade: N1 and N2 columns swapped."""
    m = signals.copy()
    m["N1"], m["N2"] = signals["N2"], signals["N1"]
    return m


@pytest.fixture(scope="session")
def saccade_fmu(fmu_path, saccade_input):
    return simulate(fmu_path, input=saccade_input, output_interval=DT, stop_time=STOP)


@pytest.fixture(scope="session")
def input_segments(saccade_input):
    return ref.segments_from_table(saccade_input["time"], saccade_input["N1"],
                                   saccade_input["N2"])


@pytest.fixture(scope="session")
def saccade_ref(saccade_fmu, input_segments):
    """Reference states at the FMU's output times."""
    return ref.simulate_reference(saccade_fmu["time"], input_segments,
                                  params=ref.make_params())


# --------------------------------------------------------------------------
# the reference itself (cheap sanity checks against model.md numbers)
# --------------------------------------------------------------------------

def test_reference_equilibrium_and_statics():
    p = ref.make_params()
    z0 = ref.equilibrium(p)
    assert ref.T0_of(p) == pytest.approx(14.7260138, abs=5e-8)
    assert np.max(np.abs(ref.rhs(0.0, z0, p["N0"], p["N0"], p))) == 0.0
    seg = ref.pulse_step(10.0, 0.05)
    st = ref.static_position(seg.N1[-1], seg.N2[-1], p, guess=10.0)
    assert st["theta"] == pytest.approx(9.6815, abs=1e-4)      # model.md 6
    for A, expect in [(5, 4.838), (20, 19.375), (30, 28.572), (40, 35.964)]:
        s = ref.pulse_step(A, 0.05)
        assert ref.static_position(s.N1[-1], s.N2[-1], p, guess=A)["theta"] == \
            pytest.approx(expect, abs=1.5e-3)


# --------------------------------------------------------------------------
# packaging / model description
# --------------------------------------------------------------------------

def test_validate_api(fmu_path):
    from fmpy.validation import validate_fmu
    problems = validate_fmu(str(fmu_path))
    assert problems == [], "\n".join(problems)


def test_validate_cli(fmu_path):
    r = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(fmu_path)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "No problems found" in r.stdout


def test_model_description_contract(model_description):
    md = model_description
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None
    assert md.coSimulation.modelIdentifier == "eye"
    ex = md.defaultExperiment
    assert ex is not None
    assert float(ex.startTime) == 0.0
    assert float(ex.stopTime) == pytest.approx(0.5)
    assert float(ex.stepSize) == 1.5625e-5        # explicit ME survives it (test_compliance)
    var = {v.name: v for v in md.modelVariables}
    for n in ("N1", "N2"):
        assert var[n].causality == "input" and var[n].type == "Real"
        assert float(var[n].start) == pytest.approx(20.6)
    for n in OUTPUTS:
        assert var[n].causality == "output" and var[n].type == "Real", n
    for n, v in ref.DEFAULT_PARAMS.items():
        assert n in var, f"parameter {n} missing"
        assert var[n].causality == "parameter", n
        assert float(var[n].start) == pytest.approx(v, rel=1e-12), n


def test_input_file_is_seed_pulse_step(saccade_input, input_segments):
    t = saccade_input["time"]
    assert saccade_input.dtype.names == ("time", "N1", "N2")
    # each switch is two rows with the same time (fmpy: discontinuity)
    dup = t[1:][np.diff(t) == 0]
    np.testing.assert_allclose(np.unique(dup), [0.05, 0.07, 0.076], atol=1e-12)
    seed = ref.pulse_step(10.0, 0.05)
    np.testing.assert_allclose(input_segments.t, seed.t, atol=1e-12)
    np.testing.assert_allclose(input_segments.N1, seed.N1, atol=1e-9)
    np.testing.assert_allclose(input_segments.N2, seed.N2, atol=1e-9)
    assert t[-1] >= STOP - 1e-12


# --------------------------------------------------------------------------
# simulations
# --------------------------------------------------------------------------

def test_rest_10s(fmu_path):
    p = ref.make_params()
    T0 = ref.T0_of(p)
    r = simulate(fmu_path, stop_time=10.0, output_interval=DT)
    assert r["time"][-1] == pytest.approx(10.0)
    assert len(r) == 10001
    assert np.max(np.abs(r["theta"])) < 1e-12
    assert np.max(np.abs(r["theta_dot"])) < 1e-10
    np.testing.assert_allclose(r["F_t1"], T0, rtol=0, atol=1e-10)
    np.testing.assert_allclose(r["F_t2"], T0, rtol=0, atol=1e-10)
    np.testing.assert_allclose(r["a1"], p["N0"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(r["a2"], p["N0"], rtol=0, atol=1e-10)


def test_saccade_matches_reference(saccade_fmu, saccade_ref):
    r = saccade_fmu
    assert len(r) == 501
    np.testing.assert_allclose(r["time"], np.arange(501) * DT, atol=1e-12)
    report = []
    ok = True
    for name in OUTPUTS:
        err = np.abs(r[name] - saccade_ref[:, ref.IDX[name]])
        k = int(np.argmax(err))
        report.append(f"{name}: max |FMU - ref| = {err[k]:.3e} at t = {r['time'][k]:.3f} s"
                      f" (tol {TOL[name]:g})")
        ok &= bool(err[k] <= TOL[name])
    assert ok, "\n".join(report)


def test_saccade_onset_timing(saccade_fmu):
    """The pulse is applied on the step starting at the switch time (fmpy
    applies the post-event value there): nothing moves before 50 ms."""
    r = saccade_fmu
    t = r["time"]
    before = t <= 0.05 + 1e-12
    assert np.all(r["theta"][before] == 0.0)
    assert np.all(r["a1"][before] == pytest.approx(20.6, abs=1e-12))
    i = int(np.argmin(np.abs(t - 0.051)))
    assert r["a1"][i] > 30.0 and r["a2"][i] < 15.0


def test_saccade_shape(saccade_fmu, input_segments):
    r = saccade_fmu
    m = ref.saccade_metrics(r["time"], r["theta"], r["theta_dot"])
    assert 380.0 <= m["peak_velocity"] <= 420.0, m
    assert m["n_velocity_peaks"] == 1, m
    assert 0.040 <= m["duration"] <= 0.055, m
    assert 0.05 < m["t_start"] < 0.06, m
    # small or no overshoot: never beyond the target, < 0.25 deg beyond the end value
    assert np.max(r["theta"]) < 10.0, m
    assert m["overshoot"] < 0.25, m
    assert np.min(r["theta_dot"]) > -0.05 * m["peak_velocity"]
    # about 3 % short of 10 deg, approaching the static end position
    st = ref.static_position(input_segments.N1[-1], input_segments.N2[-1],
                             ref.make_params(), guess=10.0)["theta"]
    assert 9.5 <= m["final_angle"] <= 9.8, m
    i300 = int(np.argmin(np.abs(r["time"] - 0.3)))
    assert abs(m["final_angle"] - st) < 0.01
    assert abs(m["final_angle"] - st) < abs(r["theta"][i300] - st)
    # agonist tension rises by about 20 g over fixation; tendons stay taut
    rise = np.max(r["F_t1"]) - r["F_t1"][0]
    assert 12.0 <= rise <= 30.0, rise
    assert min(np.min(r["F_t1"]), np.min(r["F_t2"])) > 0.0


def test_mirror_symmetry(fmu_path, saccade_input, saccade_fmu):
    p = ref.make_params()
    taus = {k: v for k, v in ref.mirrored_params(p).items() if k.startswith("tau")}
    m = simulate(fmu_path, input=mirrored_input(saccade_input), output_interval=DT,
                 stop_time=STOP, start_values=taus)
    r = saccade_fmu
    assert np.max(np.abs(r["theta"])) > 9.0  # really a saccade
    np.testing.assert_allclose(m["theta"], -r["theta"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(m["theta_dot"], -r["theta_dot"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(m["F_t1"], r["F_t2"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(m["F_t2"], r["F_t1"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(m["a1"], r["a2"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(m["a2"], r["a1"], rtol=0, atol=1e-9)


def test_time_constants_are_effective(fmu_path, saccade_input, saccade_fmu):
    """Control for the mirror test: the tau start values really reach the model."""
    m = simulate(fmu_path, input=saccade_input, output_interval=DT, stop_time=STOP,
                 start_values={"tau1_act": 5.7e-3})
    assert np.max(np.abs(m["theta_dot"])) > np.max(np.abs(saccade_fmu["theta_dot"])) + 20.0


@pytest.mark.parametrize("validate", [True, False])
def test_invalid_parameter_rejected(fmu_path, model_description, validate):
    assert "M" in {v.name for v in model_description.modelVariables}
    # control: a valid explicit value is accepted
    simulate(fmu_path, stop_time=0.01, output_interval=DT, start_values={"M": 1e-5},
             validate=validate)
    with pytest.raises(Exception):
        simulate(fmu_path, stop_time=0.01, output_interval=DT, start_values={"M": -1.0},
                 validate=validate)


def test_cli_simulate(fmu_path, input_csv, saccade_fmu, tmp_path):
    from fmpy.util import read_csv
    out = tmp_path / "out.csv"
    r = subprocess.run([sys.executable, "-m", "fmpy", "simulate", str(fmu_path),
                        "--input-file", str(input_csv), "--output-file", str(out),
                        "--output-interval", "1e-3"],
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    res = read_csv(str(out))
    assert res["time"][-1] == pytest.approx(STOP)       # DefaultExperiment stopTime
    assert len(res) == len(saccade_fmu)
    assert res["theta"][-1] == pytest.approx(saccade_fmu["theta"][-1], rel=0, abs=1e-12)
    np.testing.assert_allclose(res["theta"], saccade_fmu["theta"], rtol=0, atol=1e-12)
