"""Tests of the packaged generator target/fmu/saccade_generator.fmu through fmpy, against the
seed's pulse-step law as reference.py writes it (model.md 4.2, 5) and, for the generator's
options, against the rules the README states, written out again here."""

from __future__ import annotations

import numpy as np
import pytest

import reference as ref
from conftest import REPO_ROOT

GENERATOR_FMU = REPO_ROOT / "target" / "fmu" / "saccade_generator.fmu"
TAUS = ("tau1_act", "tau1_deact", "tau2_act", "tau2_deact")
CALCULATED = TAUS + ("pulse_height", "pulse_duration", "pause_duration", "agonist_step",
                     "antagonist_step")


@pytest.fixture(scope="module")
def generator_fmu():
    if not GENERATOR_FMU.is_file():
        pytest.fail(f"{GENERATOR_FMU} missing: run `cargo run --release -p fmu-build`",
                    pytrace=False)
    return str(GENERATOR_FMU)


def run(generator_fmu, stop_time=0.2, dt=1e-3, output=("N1", "N2"), **start_values):
    from fmpy import simulate_fmu
    return simulate_fmu(generator_fmu, start_values=start_values, output=list(output),
                        stop_time=stop_time, output_interval=dt)


def calculated(generator_fmu, **start_values):
    r = run(generator_fmu, stop_time=1e-3, output=CALCULATED, **start_values)
    return {n: float(r[n][0]) for n in CALCULATED}


def test_validates(generator_fmu):
    from fmpy.validation import validate_fmu
    problems = validate_fmu(generator_fmu)
    assert problems == [], "\n".join(problems)


def test_interface(generator_fmu):
    from fmpy import read_model_description
    md = read_model_description(generator_fmu)
    assert md.coSimulation.modelIdentifier == "saccade_generator"
    var = {v.name: v for v in md.modelVariables}
    for n in ("N1", "N2"):
        assert var[n].causality == "output" and var[n].type == "Real"
    starts = {"amplitude": 10.0, "onset": 0.05, "pulse_width": 0.0, "pulse_max": 0.0,
              "N0": 20.6}
    for n, start in starts.items():
        assert var[n].causality == "parameter", n
        assert float(var[n].start) == start, n
    floor = var["antagonist_floor"]
    assert (floor.causality, floor.type, floor.start) == ("parameter", "Boolean", "false")
    for n in CALCULATED:
        assert var[n].causality == "calculatedParameter", n


@pytest.mark.parametrize("amplitude", [10.0, -10.0, 3.0, 30.0, -35.0])
def test_drives_are_the_seed_pulse_step(generator_fmu, amplitude):
    r = run(generator_fmu, amplitude=amplitude)
    t = np.round(r["time"], 12)
    seed = ref.pulse_step(amplitude, 0.05)
    N1, N2 = seed.sample(t)
    # right-continuous: at each switch time the output already has the new value
    np.testing.assert_allclose(r["N1"], N1, rtol=0, atol=1e-9)
    np.testing.assert_allclose(r["N2"], N2, rtol=0, atol=1e-9)
    assert r["N1"][t == 0.05][0] == (55 + 11 * abs(amplitude) if amplitude > 0 else 0.5)


@pytest.mark.parametrize("amplitude", [10.0, -10.0, 25.0, -40.0])
def test_time_constants_follow_model_md_5(generator_fmu, amplitude):
    got = calculated(generator_fmu, amplitude=amplitude)
    expected = ref.pulse_step_taus(amplitude)
    for n in TAUS:
        assert got[n] == pytest.approx(expected[n], rel=1e-12, abs=1e-15), n


def test_pulse_width_parameter(generator_fmu):
    r = run(generator_fmu, amplitude=10.0, pulse_width=0.014)
    t = np.round(r["time"], 12)
    assert np.all(r["N1"][(t >= 0.05) & (t < 0.064)] == 165.0)
    assert np.all(np.abs(r["N1"][t >= 0.064] - 44.1) < 1e-12)
    assert np.all(r["N2"][(t >= 0.05) & (t < 0.070)] == 0.5)      # pause = width + 6 ms
    assert np.all(np.abs(r["N2"][t >= 0.070] - 13.2) < 1e-12)


@pytest.mark.parametrize("amplitude", [10.0, 17.0, 30.0, -40.0])
def test_pulse_cap(generator_fmu, amplitude):
    """Cap rule (README): height min(55 + 11|A|, pulse_max), width unchanged (10 + |A|) ms."""
    a = abs(amplitude)
    got = calculated(generator_fmu, amplitude=amplitude, pulse_max=250.0)
    assert got["pulse_height"] == pytest.approx(min(55 + 11 * a, 250.0), abs=1e-12)
    assert got["pulse_duration"] == pytest.approx((10 + a) * 1e-3, abs=1e-15)
    assert got["pause_duration"] == pytest.approx((16 + a) * 1e-3, abs=1e-15)
    r = run(generator_fmu, amplitude=amplitude, pulse_max=250.0)
    assert max(np.max(r["N1"]), np.max(r["N2"])) == pytest.approx(min(55 + 11 * a, 250.0))


@pytest.mark.parametrize("amplitude", [20.0, 30.0, 40.0, -40.0])
def test_antagonist_floor(generator_fmu, amplitude):
    """Floor rule (README): antagonist step max(0, N0 - 0.74|A|), the deficit added to the
    agonist step, so that the step difference stays 3.09|A|."""
    a = abs(amplitude)
    seed = calculated(generator_fmu, amplitude=amplitude)
    fixed = calculated(generator_fmu, amplitude=amplitude, antagonist_floor=True)
    assert seed["antagonist_step"] == pytest.approx(20.6 - 0.74 * a, abs=1e-12)
    assert fixed["antagonist_step"] == pytest.approx(max(0.0, 20.6 - 0.74 * a), abs=1e-12)
    assert fixed["agonist_step"] - fixed["antagonist_step"] == pytest.approx(3.09 * a, abs=1e-9)
    r = run(generator_fmu, amplitude=amplitude, antagonist_floor=True)
    assert min(np.min(r["N1"]), np.min(r["N2"])) >= 0.0


@pytest.mark.parametrize("bad", [{"pulse_max": 40.0},
                                 {"amplitude": 60.0}, {"onset": -0.01}])
def test_bad_parameters_are_refused(generator_fmu, bad):
    run(generator_fmu, stop_time=0.01, pulse_max=250.0)     # control: a valid value is fine
    with pytest.raises(Exception):
        run(generator_fmu, stop_time=0.01, **bad)


def test_fmutool_check(generator_fmu):
    """fmu-manipulation-toolbox's conformity and semantic checks, a second checker."""
    import subprocess
    import sys
    fmutool = REPO_ROOT / ".venv" / "bin" / "fmutool"
    command = [str(fmutool)] if fmutool.exists() else \
        [sys.executable, "-m", "fmu_manipulation_toolbox.cli.fmutool"]
    r = subprocess.run(command + ["-input", generator_fmu, "-check"], capture_output=True,
                       text=True, timeout=120)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "seems to be compliant with FMI-2.0" in out, out
    assert "No semantic error" in out, out
