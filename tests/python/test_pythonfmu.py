"""The plant with a controller that is not ours: a closed-loop burst controller written in
Python (controllers/burst_controller.py), built into an FMU with pythonfmu, coupled with
eye.fmu through fmpy (both directions: eye.theta -> controller.theta, controller.N1/N2 ->
eye.N1/N2). The eye's response is checked against reference.py driven by the drives that the
controller actually issued."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import reference as ref
from conftest import HERE, REPO_ROOT
from oculomotor_fmu.master import Slave

STEP = 1e-3
STOP = 0.25


@pytest.fixture(scope="module")
def controller_fmu(tmp_path_factory):
    out = tmp_path_factory.mktemp("pythonfmu")
    pythonfmu = REPO_ROOT / ".venv" / "bin" / "pythonfmu"
    command = [str(pythonfmu)] if pythonfmu.exists() else [sys.executable, "-m", "pythonfmu"]
    r = subprocess.run(command + ["build", "-f", str(HERE / "controllers" / "burst_controller.py"),
                                  "-d", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    path = out / "BurstController.fmu"
    assert path.is_file(), r.stdout + r.stderr
    return path


@pytest.fixture(scope="module")
def closed_loop(controller_fmu, fmus):
    """Fixed-step master: at each communication point the eye's angle goes to the controller
    and the controller's drives to the eye, then both step."""
    controller = Slave(controller_fmu, "controller")
    eye = Slave(fmus.eye, "eye")
    try:
        controller.start({"target": 10.0, "burst": 150.0, "switch_fraction": 0.6})
        eye.start(ref.pulse_step_taus(10.0))
        n = int(round(STOP / STEP))
        rows = []
        for k in range(n + 1):
            t = k * STEP
            theta, theta_dot = eye.get(["theta", "theta_dot"])
            N1, N2, burst_ended = controller.get(["N1", "N2", "burst_ended"])
            rows.append((t, theta, theta_dot, N1, N2, burst_ended))
            if k == n:
                break
            eye.set({"N1": N1, "N2": N2})
            controller.set({"theta": theta})
            controller.fmu.doStep(t, STEP)
            eye.fmu.doStep(t, STEP)
        controller.fmu.terminate()
        eye.fmu.terminate()
    finally:
        controller.close()
        eye.close()
    return np.rec.fromrecords(rows, names="time,theta,theta_dot,N1,N2,burst_ended")


def test_controller_fmu_validates(controller_fmu):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(controller_fmu)) == []


def test_the_loop_makes_a_saccade(closed_loop):
    r = closed_loop
    m = ref.saccade_metrics(r["time"], r["theta"], r["theta_dot"])
    burst_end = r["burst_ended"][-1]
    assert 0.055 < burst_end < 0.09, burst_end             # the feedback ended the burst
    assert np.all(r["N1"][(r["time"] > 0.0505) & (r["time"] < burst_end - 1e-9)] == 150.0)
    assert 250 < m["peak_velocity"] < 500, m
    assert m["n_velocity_peaks"] == 1, m
    assert 9.0 < r["theta"][-1] < 10.5, m


def test_plant_follows_the_reference_under_the_foreign_drive(closed_loop):
    """The drives the controller issued, held over each step, fed to reference.py."""
    r = closed_loop
    change = np.r_[True, (np.diff(r["N1"]) != 0) | (np.diff(r["N2"]) != 0)]
    segments = ref.Segments(r["time"][change], r["N1"][change], r["N2"][change])
    expected = ref.simulate_reference(r["time"], segments,
                                      params=ref.make_params(ref.pulse_step_taus(10.0)))
    assert np.max(np.abs(r["theta"] - expected[:, ref.IDX["theta"]])) < 1e-6
    assert np.max(np.abs(r["theta_dot"] - expected[:, ref.IDX["theta_dot"]])) < 1e-4
