"""FMI compliance of the packaged ME + CS FMU target/fmu/eye.fmu, through the
tools exactly as users run them: fmpy (Model Exchange with CVode and Euler,
validation, FMU state, directional derivatives) and the FMU Manipulation
Toolbox checker (``fmutool -input eye.fmu -check``)."""

from __future__ import annotations

import ctypes
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import reference as ref

DT = 1e-3
STOP = 0.5
OUTPUTS = ["theta", "theta_dot", "F_t1", "F_t2", "a1", "a2"]
VR = {"theta": 1, "theta_dot": 2, "F_t1": 3, "F_t2": 4, "a1": 5, "a2": 6, "N1": 10, "N2": 11}
VR_STATES = [1, 2, 20, 21, 22, 23, 3, 4, 5, 6]          # z1..z10 (model.md 2)
VR_DERIVATIVES = [40, 41, 42, 43, 44, 45, 46, 47, 48, 49]
NX = 10

# ME (CVode, rtol 1e-10) against CS (RK4, 10 us substeps) and against the SciPy
# reference (Radau, rtol 1e-11). Measured: ME-CS 1.8e-8 deg / 2.0e-6 deg/s, and
# CS itself is 1.6e-8 deg / 1.8e-6 deg/s from the reference (test_eye_fmu.py),
# i.e. both are at the level of the RK4 truncation error of the CS side. The
# tolerances (those of test_eye_fmu.py) leave a margin of ~50 and are still
# ~1000x below what a loose ME tolerance (rtol 1e-4: 1.6e-3 deg, 0.10 deg/s) or
# any modelling difference produces.
TOL = {"theta": 1e-6, "theta_dot": 1e-4}


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------

def simulate(fmu_path, **kw):
    from fmpy import simulate_fmu
    kw.setdefault("output", OUTPUTS)
    kw.setdefault("stop_time", STOP)
    return simulate_fmu(str(fmu_path), **kw)


def drop_event_duplicates(result, events=(0.05, 0.07, 0.076)):
    """fmpy's ME loop records two rows at each input event (before and after the
    event iteration). States are continuous, so both rows must agree; keep the
    second one."""
    t = result["time"]
    dup = np.flatnonzero(np.diff(t) == 0)
    np.testing.assert_allclose(t[dup], events, rtol=0, atol=1e-12)
    for name in result.dtype.names[1:]:
        np.testing.assert_array_equal(result[name][dup], result[name][dup + 1])
    return np.delete(result, dup)


def max_err(a, b, name):
    return float(np.max(np.abs(a[name] - b[name])))


@pytest.fixture(scope="module")
def cs_result(fmu_path, saccade_input):
    return simulate(fmu_path, input=saccade_input, output_interval=DT)


@pytest.fixture(scope="module")
def ref_states(cs_result, saccade_input):
    seg = ref.segments_from_table(saccade_input["time"], saccade_input["N1"],
                                  saccade_input["N2"])
    return ref.simulate_reference(cs_result["time"], seg, params=ref.make_params())


def me_cvode(fmu_path, saccade_input, rtol):
    r = simulate(fmu_path, fmi_type="ModelExchange", solver="CVode",
                 relative_tolerance=rtol, input=saccade_input, output_interval=DT)
    return drop_event_duplicates(r)


def extracted(fmu_path, tmp_path_factory):
    from fmpy import extract
    return extract(str(fmu_path), unzipdir=str(tmp_path_factory.mktemp("eye_fmu")))


@pytest.fixture(scope="module")
def unzipdir(fmu_path, tmp_path_factory):
    return extracted(fmu_path, tmp_path_factory)


def drives(t):
    """Seed pulse-step controller of the 10 deg input file (onset 50 ms) held
    over the step that starts at t."""
    return ref.pulse_step(10.0, 0.05).at(t + 1e-12)


# --------------------------------------------------------------------------
# Model Exchange through fmpy's own solvers
# --------------------------------------------------------------------------

def test_model_description_offers_me_and_cs(model_description):
    md = model_description
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "eye"
    assert md.numberOfContinuousStates == NX
    assert md.numberOfEventIndicators == 0
    for iface in (md.modelExchange, md.coSimulation):
        assert iface.canGetAndSetFMUstate and iface.canSerializeFMUstate
        assert iface.providesDirectionalDerivative
    states = [d.variable.valueReference for d in md.derivatives]
    assert states == VR_DERIVATIVES
    assert [d.variable.derivative.valueReference for d in md.derivatives] == VR_STATES


def test_me_cvode_matches_cs_and_reference(fmu_path, saccade_input, cs_result, ref_states):
    tight = me_cvode(fmu_path, saccade_input, 1e-10)
    loose = me_cvode(fmu_path, saccade_input, 1e-4)
    for r in (tight, loose):
        assert len(r) == len(cs_result)
        np.testing.assert_allclose(r["time"], cs_result["time"], rtol=0, atol=1e-12)
    assert np.max(tight["theta"]) > 9.0          # a real saccade
    report, ok = [], True
    for name, tol in TOL.items():
        e_cs = max_err(tight, cs_result, name)
        e_ref = float(np.max(np.abs(tight[name] - ref_states[:, ref.IDX[name]])))
        e_loose = max_err(loose, cs_result, name)
        report.append(f"{name}: |ME(1e-10) - CS| {e_cs:.2e}, |ME(1e-10) - ref| {e_ref:.2e},"
                      f" |ME(1e-4) - CS| {e_loose:.2e} (tol {tol:g})")
        ok &= e_cs <= tol and e_ref <= tol
        # the ME result depends on fmpy's integrator: the loose run is measurably
        # worse, so ME really integrates the derivatives (no CS values passed through)
        ok &= e_loose > 100 * e_cs and e_loose > 10 * tol
    print("\n".join(report))
    assert ok, "\n".join(report)


def test_me_command_line_cvode_matches_cs(fmu_path, input_csv, cs_result, tmp_path):
    """The command line users type: ``fmpy simulate --interface-type ModelExchange``."""
    from fmpy.util import read_csv
    out = tmp_path / "me.csv"
    r = subprocess.run(
        [sys.executable, "-m", "fmpy", "simulate", str(fmu_path),
         "--interface-type", "ModelExchange", "--solver", "CVode",
         "--relative-tolerance", "1e-10", "--input-file", str(input_csv),
         "--output-interval", str(DT), "--stop-time", str(STOP),
         "--output-variables", *OUTPUTS, "--output-file", str(out)],
        capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    me = drop_event_duplicates(read_csv(str(out)))
    np.testing.assert_array_equal(me["time"], cs_result["time"])
    for name in TOL:
        assert max_err(me, cs_result, name) < TOL[name], name


def test_me_euler(fmu_path, saccade_input, cs_result):
    """fmpy's forward Euler takes one step per output interval, so the output
    interval is the step; first-order convergence to the CS result (stop at
    0.2 s to keep it quick: the saccade is over by then)."""
    errs = {}
    for h in (2e-5, 1e-5):
        r = simulate(fmu_path, fmi_type="ModelExchange", solver="Euler", step_size=h,
                     output_interval=h, input=saccade_input, stop_time=0.2,
                     output=["theta", "theta_dot"])
        r = drop_event_duplicates(r)
        n = round(0.2 / h) + 1
        assert len(r) == n
        sub = r[::round(DT / h)]
        cs = cs_result[:len(sub)]
        np.testing.assert_allclose(sub["time"], cs["time"], rtol=0, atol=1e-9)
        errs[h] = (max_err(sub, cs, "theta"), max_err(sub, cs, "theta_dot"))
    print("Euler max |ME - CS| (theta, theta_dot):", errs)
    e2, e1 = errs[2e-5], errs[1e-5]
    assert e1[0] < 2e-3 and e1[1] < 0.25                    # measured 1.3e-3, 0.17
    for i in range(2):
        assert 1.8 < e2[i] / e1[i] < 2.2, errs              # first order


def test_me_euler_at_the_default_experiment_step(fmu_path, model_description, saccade_input,
                                                 cs_result):
    """An explicit fixed-step ME importer that steps at the DefaultExperiment stepSize
    (fmpy's Euler steps at its output interval, here set to it: fmpy does not read the
    stepSize for ME) runs the whole 10 deg saccade (at 1 ms, fmpy's default for this run, it
    diverges: see the next test)."""
    h = float(model_description.defaultExperiment.stepSize)
    assert 1e-3 / h == round(1e-3 / h), h                  # divides the pulse-step's switches
    r = drop_event_duplicates(simulate(fmu_path, fmi_type="ModelExchange", solver="Euler",
                                       step_size=h, output_interval=h, input=saccade_input,
                                       output=["theta", "theta_dot"]))
    sub = r[::round(DT / h)]
    assert len(sub) == len(cs_result)
    assert max_err(sub, cs_result, "theta") < 5e-3               # first order in h


def test_the_plain_fmpy_euler_command_stops_with_the_reason(fmu_path, input_csv, tmp_path):
    """Issue 8's command as a user types it: fmpy steps forward Euler at 1 ms (it ignores the
    stepSize for ME), which diverges; the FMU refuses the first state beyond theta_max with
    fmi2Discard and a logged reason, so fmpy fails with that reason instead of writing 1e48 deg.
    (A subprocess: fmpy's native logger proxy keeps one logger per process.)"""
    out = tmp_path / "euler.csv"
    r = subprocess.run([sys.executable, "-m", "fmpy", "simulate", str(fmu_path),
                        "--interface-type", "ModelExchange", "--solver", "Euler",
                        "--input-file", str(input_csv), "--output-file", str(out)],
                       capture_output=True, text=True, timeout=120)
    text = r.stdout + r.stderr
    assert r.returncode != 0, text
    assert "fmi2SetContinuousStates failed with status 2 (discard)" in text, text
    assert "beyond theta_max = 90 deg" in text, text
    assert not out.exists()


def seed_input(amplitude, stop):
    """The seed pulse-step of reference.py as an fmpy input table (each switch two rows)."""
    seg = ref.pulse_step(amplitude, 0.05)
    rows = [(0.0, seg.N1[0], seg.N2[0])]
    for i in range(1, len(seg.t)):
        rows += [(seg.t[i], seg.N1[i - 1], seg.N2[i - 1]), (seg.t[i], seg.N1[i], seg.N2[i])]
    rows.append((stop, seg.N1[-1], seg.N2[-1]))
    return seg, np.array(rows, dtype=[("time", float), ("N1", float), ("N2", float)])


@pytest.mark.parametrize("amplitude", [30.0, -30.0, 50.0, -50.0])
def test_me_euler_default_experiment_step_is_safe_for_large_saccades(fmu_path, model_description,
                                                                     amplitude):
    """Forward Euler at the DefaultExperiment stepSize (15.625 us) lands the seed law's 30 and
    50 deg saccades, either way, where the independent reference does (measured 3.5e-4 deg);
    at 4x that step (62.5 us) the 50 deg one ends more than 4 deg beyond it, so the documented
    step is the safe one, not a conservative guess."""
    h = float(model_description.defaultExperiment.stepSize)
    stop = 0.3
    seg, table = seed_input(amplitude, stop)
    taus = ref.pulse_step_taus(amplitude)
    t = np.round(np.arange(0, round(stop / DT) + 1) * DT, 12)
    final = ref.simulate_reference(t, seg, params=ref.make_params(taus))[-1, 0]
    ends = {}
    for step in (h, 4 * h):
        r = simulate(fmu_path, fmi_type="ModelExchange", solver="Euler", step_size=step,
                     output_interval=step, input=table, stop_time=stop, start_values=taus,
                     output=["theta"])
        ends[step] = float(r["theta"][-1])
    print(f"Euler {amplitude:+g} deg: final {ends} against the reference {final}")
    assert ends[h] == pytest.approx(final, abs=2e-3)
    if abs(amplitude) == 50:
        assert abs(ends[4 * h] - final) > 4.0                    # measured 4.34 deg


# --------------------------------------------------------------------------
# validators
# --------------------------------------------------------------------------

def test_fmpy_validate(fmu_path):
    from fmpy.validation import validate_fmu
    problems = validate_fmu(str(fmu_path))
    assert problems == [], "\n".join(problems)
    r = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(fmu_path)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "No problems found" in r.stdout


def fmutool_check(path):
    exe = Path(sys.executable).parent / "fmutool"
    exe = str(exe) if exe.is_file() else shutil.which("fmutool")
    if exe is None:
        pytest.fail("fmutool not found: pip install -r tests/python/requirements.txt",
                    pytrace=False)
    r = subprocess.run([exe, "-input", str(path), "-check"], capture_output=True,
                       text=True, timeout=120)
    return r.returncode, r.stdout + r.stderr


def test_fmutool_check(fmu_path):
    rc, out = fmutool_check(fmu_path)
    print(out)
    assert rc == 0, out
    assert "This FMU seems to be compliant with FMI-2.0." in out, out
    assert "No semantic error against the FMI-2 standard." in out, out
    assert not [line for line in out.splitlines() if "ERROR" in line or "WARNING" in line], out


@pytest.mark.parametrize("old, new, expect", [
    # schema violation: an attribute the XSD does not allow
    ('variableNamingConvention="flat"', 'variableNamingConvention="flat" bogus="1"',
     "does not validate"),
    # semantic violation the XSD cannot express: an input must not be fixed
    ('causality="input" variability="continuous"', 'causality="input" variability="fixed"',
     "semantic error"),
], ids=["xsd", "semantic"])
def test_fmutool_check_detects_broken_copy(fmu_path, tmp_path, old, new, expect):
    """Control for test_fmutool_check: the checker does fail on a defective copy."""
    bad = tmp_path / "bad.fmu"
    with zipfile.ZipFile(fmu_path) as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                text = data.decode("utf-8")
                assert old in text
                data = text.replace(old, new, 1).encode("utf-8")
            dst.writestr(item, data)
    rc, out = fmutool_check(bad)
    assert rc != 0, out
    assert expect in out, out


# --------------------------------------------------------------------------
# FMU state and directional derivatives through fmpy's low-level API
# --------------------------------------------------------------------------

def new_slave(md, unzipdir, name="eye"):
    from fmpy.fmi2 import FMU2Slave
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu


def run_steps(fmu, k0, k1):
    """Steps k0..k1-1 of 1 ms with the pulse-step drives; all outputs after each."""
    out = []
    for k in range(k0, k1):
        t = k * DT
        fmu.setReal([VR["N1"], VR["N2"]], list(drives(t)))
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
        out.append(fmu.getReal([VR[n] for n in OUTPUTS] + VR_STATES[2:6]))
    return np.array(out)


def test_fmu_state_round_trip(model_description, unzipdir):
    fmu = new_slave(model_description, unzipdir)
    other = None
    try:
        run_steps(fmu, 0, 60)                         # mid-saccade at 60 ms
        state = fmu.getFMUstate()
        blob = fmu.serializeFMUstate(state)
        assert isinstance(blob, bytes) and len(blob) > 0
        first = run_steps(fmu, 60, 120)
        assert np.max(first[:, 1]) > 300.0            # theta_dot: really mid-saccade

        fmu.setFMUstate(state)                        # in-memory copy
        again = run_steps(fmu, 60, 120)
        assert np.array_equal(first, again)           # bit for bit

        restored = fmu.deSerializeFMUstate(blob)      # serialized copy
        fmu.setFMUstate(restored)
        replay = run_steps(fmu, 60, 120)
        assert np.array_equal(first, replay)
        fmu.freeFMUstate(restored)

        # the blob restores a fresh instance too
        other = new_slave(model_description, unzipdir, "eye2")
        s2 = other.deSerializeFMUstate(blob)
        other.setFMUstate(s2)
        assert np.array_equal(first, run_steps(other, 60, 120))
        other.freeFMUstate(s2)
        fmu.freeFMUstate(state)
    finally:
        for f in (fmu, other):
            if f is not None:
                f.terminate()
                f.freeInstance()


def test_cs_directional_derivatives_no_feedthrough(model_description, unzipdir):
    fmu = new_slave(model_description, unzipdir)
    try:
        run_steps(fmu, 0, 60)
        outs = [VR[n] for n in OUTPUTS]
        d = fmu.getDirectionalDerivative(outs, [VR["N1"], VR["N2"]], [1.0, -2.0])
        assert list(d) == [0.0] * len(outs)           # outputs are states
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_me_directional_derivatives(model_description, unzipdir):
    """Analytic Jacobian of the FMU (fmi2GetDirectionalDerivative through
    fmpy's FMU2Model) at a mid-saccade state against central differences of
    fmi2GetDerivatives, and against reference.jac / reference.rhs."""
    from fmpy.fmi2 import FMU2Model
    md = model_description
    p = ref.make_params()
    # mid-saccade: the reference state 15 ms after onset (pulse on, antagonist paused)
    t_mid = 0.065
    seg = ref.pulse_step(10.0, 0.05)
    z = ref.simulate_reference([0.0, t_mid], seg, params=p)[-1]
    N1, N2 = seg.at(t_mid)
    assert z[1] > 100.0 and N1 == 165.0 and N2 == 0.5

    fmu = FMU2Model(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="eye-me")
    fmu.instantiate()
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        while fmu.newDiscreteStates()[0]:
            pass
        fmu.enterContinuousTimeMode()
        fmu.setTime(t_mid)

        x = np.array(z, dtype=float)
        dx = np.zeros(NX)
        px = x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        pdx = dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double))

        def f(state, u):
            x[:] = state
            fmu.setReal([VR["N1"], VR["N2"]], list(u))
            fmu.setContinuousStates(px, NX)
            fmu.getDerivatives(pdx, NX)
            return dx.copy()

        u0 = np.array([N1, N2])
        f0 = f(z, u0)
        np.testing.assert_allclose(f0, ref.rhs(t_mid, z, N1, N2, p), rtol=1e-12, atol=1e-9)

        # analytic columns: d(der)/d(state_j) and d(der)/d(N_j), at (z, u0)
        f(z, u0)
        knowns = VR_STATES + [VR["N1"], VR["N2"]]
        J = np.array([fmu.getDirectionalDerivative(VR_DERIVATIVES, [vr], [1.0])
                      for vr in knowns]).T                  # 10 x 12
        # the same matrix from one call with a dense seed
        seed = np.linspace(0.5, 1.5, len(knowns))
        f(z, u0)
        dense = np.array(fmu.getDirectionalDerivative(VR_DERIVATIVES, knowns, list(seed)))
        np.testing.assert_allclose(dense, J @ seed, rtol=1e-12, atol=1e-9)

        # reference.jac is an independent analytic Jacobian of the same spec
        np.testing.assert_allclose(J[:, :NX], ref.jac(t_mid, z, N1, N2, p), rtol=1e-12, atol=1e-9)

        # central differences (the drives and states are away from every kink here)
        xu = np.concatenate([z, u0])
        fd = np.empty_like(J)
        for j in range(len(xu)):
            eps = 1e-6 * max(abs(xu[j]), 1.0)
            hi, lo = xu.copy(), xu.copy()
            hi[j] += eps
            lo[j] -= eps
            fd[:, j] = (f(hi[:NX], hi[NX:]) - f(lo[:NX], lo[NX:])) / (2 * eps)
        scale = np.max(np.abs(J), axis=1, keepdims=True)    # per derivative row
        rel = float(np.max(np.abs(J - fd) / scale))
        print(f"max |J - FD| / row scale = {rel:.2e}")
        assert rel < 1e-6
    finally:
        fmu.terminate()
        fmu.freeInstance()
