"""The generator's human law (``law = human``) through the packaged FMUs (saccade_generator.fmu
driving eye.fmu, the package's in-process master), against the human data of
../shared/docs/main-sequence.md (copied below as the reference, independently of the package's
data file, which test_shipped_data_file_holds_the_reference_table checks).

Claims (issue 10): peak velocity within 1 SD of each human mean (5, 15, 20, 30 deg and the
>= 40 deg asymptote), rising and saturating smoothly; duration linear in amplitude over 5-40
deg (R^2 >= 0.98) with a slope of 2-3 ms/deg; skewness about 0.45 up to 10 deg, falling
towards 0.2; the eye lands within 5 % of the amplitude and the step holds it there; -A is the
exact mirror of +A; the seed's law stays the default."""

from __future__ import annotations

import numpy as np
import pytest

from reference import saccade_metrics

#: main-sequence.md: amplitude (deg) -> peak velocity mean, SD (deg/s); >= 40 deg: asymptote
HUMAN_PEAK_VELOCITY = {5: (213.0, 29.0), 15: (352.0, 50.0), 20: (393.0, 50.0),
                       30: (455.0, 67.0), 40: (502.0, 32.0)}
ASYMPTOTE = (502.0, 32.0)
AMPLITUDES = list(range(1, 51))
ONSET = 0.05
STEP = 1e-4


@pytest.fixture(scope="module")
def master(fmus):
    from oculomotor_fmu.master import CoupledSaccade
    m = CoupledSaccade(fmus)
    yield m
    m.close()


def human(master, amplitude, stop_time=0.3, **options):
    return master.run(float(amplitude), stop_time=stop_time, step_size=STEP, onset=ONSET,
                      law="human", **options)


@pytest.fixture(scope="module")
def sweep(master):
    """Per amplitude 1..50 deg: the metrics (reference.py's copy) and the landing angle, the
    eye angle where the speed falls below 5 % of its peak."""
    rows = {}
    for a in AMPLITUDES:
        r = human(master, a)
        m = saccade_metrics(r["time"], r["theta"], r["theta_dot"])
        m["skewness"] = (m["t_peak"] - m["t_start"]) / m["duration"]
        m["landing"] = float(np.interp(m["t_end"], r["time"], r["theta"]))
        rows[a] = m
    print("\nhuman law: amplitude, peak velocity deg/s, duration ms, skewness, landing deg")
    for a in (1, 2, 3, 5, 7, 10, 15, 20, 25, 30, 35, 40, 45, 50):
        m = rows[a]
        print(f"  {a:2d} {m['peak_velocity']:6.1f} {m['duration'] * 1e3:6.1f} "
              f"{m['skewness']:.3f} {m['landing']:7.3f}")
    return rows


def peaks(sweep, amplitudes):
    return np.array([sweep[a]["peak_velocity"] for a in amplitudes])


@pytest.mark.parametrize("amplitude", sorted(HUMAN_PEAK_VELOCITY))
def test_peak_velocity_within_one_sd_of_the_human_mean(sweep, amplitude):
    mean, sd = HUMAN_PEAK_VELOCITY[amplitude]
    assert abs(sweep[amplitude]["peak_velocity"] - mean) <= sd, (amplitude, sweep[amplitude])


@pytest.mark.parametrize("amplitude", [40, 45, 50])
def test_peak_velocity_stays_at_the_asymptote_beyond_40_deg(sweep, amplitude):
    mean, sd = ASYMPTOTE
    assert abs(sweep[amplitude]["peak_velocity"] - mean) <= sd


def test_peak_velocity_rises_and_saturates_smoothly(sweep):
    v = peaks(sweep, range(1, 41))
    rise = np.diff(v)
    assert np.all(rise > 0), rise                       # rising at every degree
    # concave at every degree (ever smaller rises; 0.3 deg/s for the 0.1 ms sampling)
    assert np.all(np.diff(rise) < 0.3), np.diff(rise)
    # saturating: 30 -> 40 deg adds less than half of what 10 -> 20 deg adds (the human means:
    # 455 -> 502 deg/s, 47 deg/s, against about 100 from 10 to 20 deg)
    assert v[39] - v[29] < (v[19] - v[9]) / 2, (v[9], v[19], v[29], v[39])
    # and far below the seed's law, which does not saturate (model.md 6: 794 deg/s at 40 deg)
    assert v[39] < 550


def test_duration_is_linear_in_amplitude(sweep):
    a = np.arange(5, 41, dtype=float)
    d = np.array([sweep[int(x)]["duration"] * 1e3 for x in a])
    slope, intercept = np.polyfit(a, d, 1)
    r2 = 1 - np.sum((d - (slope * a + intercept)) ** 2) / np.sum((d - d.mean()) ** 2)
    print(f"\nduration 5-40 deg: {slope:.3f} ms/deg x A + {intercept:.1f} ms, R^2 = {r2:.4f}")
    assert r2 >= 0.98
    assert 2.0 <= slope <= 3.0


def test_skewness_about_045_up_to_10_deg_then_falling_towards_02(sweep):
    small = np.array([sweep[a]["skewness"] for a in range(3, 11)])
    assert np.all((small > 0.38) & (small < 0.52)), small
    assert abs(small.mean() - 0.45) < 0.03, small.mean()
    falling = np.array([sweep[a]["skewness"] for a in range(7, 51)])
    assert np.all(np.diff(falling) < 0.002), np.diff(falling)
    assert 0.17 < sweep[50]["skewness"] < 0.25
    assert sweep[40]["skewness"] < sweep[20]["skewness"] - 0.05 < sweep[10]["skewness"] - 0.1


@pytest.mark.parametrize("amplitude", range(1, 51))
def test_lands_within_5_percent_of_the_amplitude(sweep, amplitude):
    landing = sweep[amplitude]["landing"]
    assert abs(landing - amplitude) <= 0.05 * amplitude, landing


def test_single_peaked_and_overshoot_within_the_landing_tolerance(sweep):
    for a in AMPLITUDES:
        assert sweep[a]["n_velocity_peaks"] == 1, a
        assert sweep[a]["overshoot"] < 0.05 * a, (a, sweep[a]["overshoot"])


@pytest.mark.parametrize("amplitude", [10.0, 40.0])
def test_the_step_holds_the_eye_on_target(master, amplitude):
    r = human(master, amplitude, stop_time=1.5)
    assert abs(r["theta"][-1] - amplitude) < 0.005 * amplitude, r["theta"][-1]
    assert abs(r["theta_dot"][-1]) < 0.5


@pytest.mark.parametrize("amplitude", [5.0, 20.0, 40.0])
def test_negative_amplitude_is_the_exact_mirror(master, amplitude):
    plus, minus = human(master, amplitude), human(master, -amplitude)
    for name in ("theta", "theta_dot"):
        assert np.max(np.abs(plus[name] + minus[name])) < 1e-9, name
    assert np.max(np.abs(plus["F_t1"] - minus["F_t2"])) < 1e-9


def test_seed_law_is_the_default(master):
    default = master.run(20.0, stop_time=0.2, step_size=STEP, onset=ONSET)
    seed = master.run(20.0, stop_time=0.2, step_size=STEP, onset=ONSET, law="seed")
    assert np.array_equal(default["theta"], seed["theta"])
    assert np.max(np.abs(human(master, 20.0, stop_time=0.2)["theta"] - seed["theta"])) > 1.0


def test_generator_declares_law_as_an_enumeration(fmus):
    from fmpy import read_model_description
    md = read_model_description(str(fmus.generator))
    law = next(v for v in md.modelVariables if v.name == "law")
    assert law.type == "Enumeration" and law.causality == "parameter"
    assert [item.name for item in law.declaredType.items] == ["seed", "human"]
    assert int(law.start) == 1                             # seed


def test_shipped_data_file_holds_the_reference_table():
    from oculomotor_fmu import human as package_human
    data = package_human.read_main_sequence(package_human.SHIPPED_DATA)
    table = {**HUMAN_PEAK_VELOCITY, 50: ASYMPTOTE}
    assert sorted(data.amplitude) == sorted(table)
    for a, v, sd in zip(data.amplitude, data.peak_velocity, data.peak_velocity_sd):
        assert (v, sd) == table[int(a)]
    assert data.duration_ms is None          # the duration lines are second-hand (no data)
