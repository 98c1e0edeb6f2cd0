"""Each figure's claim, asserted on the numbers behind it: the figures module is run once (all
its saccades go through the generator and eye FMUs) into a temporary directory.

(oculomotor_fmu.figures, as `oculomotor-fmu figures` runs it).
Claims (docs/model.md 6, 6.1): Fig. 5 undershoot for short pulses and overshoot for long ones
with little change of peak velocity; Fig. 6 negative amplitudes mirror positive ones; Fig. 7
velocity reversals without muscle viscosity and with a tenth of the globe damping, none in the
nominal plant; main sequence: peak velocity rising with amplitude, saturating with the pulse cap,
durations within the human range for 5 to 20 deg."""

from __future__ import annotations

import pytest

from oculomotor_fmu import figures


@pytest.fixture(scope="module")
def numbers(fmus, tmp_path_factory):
    out = tmp_path_factory.mktemp("figures")
    n = figures.make_figures(fmus, out, step=1e-4)
    print(f"\nmain-sequence sweep: {n['main_sequence']['saccades']} saccades in "
          f"{n['main_sequence']['wall_time_s']:.2f} s")
    return n


def test_every_png_is_written(numbers):
    from pathlib import Path
    names = sorted(Path(p).name for p in numbers["files"])
    assert names == ["fig5_pulse_width.png", "fig6_phase_portraits.png", "fig7_oscillation.png",
                     "human_main_sequence.png", "human_skewness.png",
                     "human_velocity_profiles.png", "main_sequence.png"]
    for p in numbers["files"]:
        data = Path(p).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, p


# Fig. 5 ------------------------------------------------------------------------------------

@pytest.mark.parametrize("width", [12, 14, 16, 18])
def test_fig5_short_pulses_undershoot_then_drift_on(numbers, width):
    n = numbers["fig5"][str(width)]
    assert n["undershoot"] > 0.5, n            # fast phase ends well short of where it settles
    assert n["overshoot"] < 0.01, n            # and the eye never goes beyond
    assert n["min_velocity"] > -1.0, n         # a one-way glissadic drift


@pytest.mark.parametrize("width", [22, 24, 26, 28])
def test_fig5_long_pulses_overshoot_then_return(numbers, width):
    n = numbers["fig5"][str(width)]
    assert n["overshoot"] > 0.5, n
    assert n["min_velocity"] < -3.0, n         # glissadic return


def test_fig5_peak_velocity_changes_little(numbers):
    fig5 = numbers["fig5"]
    peaks = [n["peak_velocity"] for n in fig5.values()]
    ends = [n["theta_fast_phase_end"] for n in fig5.values()]
    assert max(peaks) / min(peaks) < 1.3
    assert max(ends) - min(ends) > 3.0         # while the trajectory changes a lot
    assert 380 < fig5["20"]["peak_velocity"] < 420


# Fig. 6 ------------------------------------------------------------------------------------

def test_fig6_negative_amplitudes_mirror_positive_ones(numbers):
    fig6 = numbers["fig6"]
    for a in ("10", "30"):
        assert fig6[f"mirror_error_{a}"] < 1e-9
        assert fig6[f"-{a}"]["peak_velocity"] == pytest.approx(-fig6[a]["peak_velocity"],
                                                                abs=1e-9)
    assert fig6["30"]["peak_velocity"] > fig6["10"]["peak_velocity"] + 100


# Fig. 7 ------------------------------------------------------------------------------------

def test_fig7_oscillation_only_without_damping(numbers):
    fig7 = numbers["fig7"]
    assert fig7["nominal"]["velocity_reversals"] == 0, fig7
    low = fig7["Bm0_B0.006"]
    assert low["velocity_reversals"] >= 2, low
    assert 10.0 < low["frequency_hz"] < 100.0, low      # "some tens of Hz"
    assert low["min_velocity"] < -0.2 * low["peak_velocity"], low


# Main sequence ----------------------------------------------------------------------------

def rows(numbers, law):
    return {row["amplitude"]: row for row in numbers["main_sequence"][law]}


def test_peak_velocity_rises_with_amplitude(numbers):
    for law in ("seed", "cap250"):
        r = rows(numbers, law)
        peaks = [r[a]["peak_velocity"] for a in sorted(r)]
        assert all(b > a for a, b in zip(peaks, peaks[1:])), law


def test_seed_law_does_not_saturate_but_the_cap_does(numbers):
    seed, cap = rows(numbers, "seed"), rows(numbers, "cap250")
    assert seed[40]["peak_velocity"] - seed[30]["peak_velocity"] > 60
    assert cap[40]["peak_velocity"] - cap[30]["peak_velocity"] < 20
    assert 500 < cap[40]["peak_velocity"] < 600            # near 550 deg/s (model.md 6)
    for a in range(1, 15):                                 # below the cap nothing changes
        assert cap[a]["peak_velocity"] == pytest.approx(seed[a]["peak_velocity"], rel=1e-12)


@pytest.mark.parametrize("amplitude", [5, 10, 15, 20])
def test_durations_within_the_human_range(numbers, amplitude):
    low, high = figures.human_duration_range(amplitude)
    for law in ("seed", "cap250"):
        d = rows(numbers, law)[amplitude]["duration_ms"]
        assert low <= d <= high, (law, amplitude, d, low, high)


# Human law (issue 10; every claim is also tested on its own in test_human_law.py) -----------

def test_human_figure_shows_the_human_law_saturating_where_the_seed_does_not(numbers):
    law = {law: {row["amplitude"]: row for row in numbers["human_law"][law]}
           for law in ("human", "seed")}
    for a, (mean, sd, _) in figures.HUMAN_PEAK_VELOCITY.items():
        assert abs(law["human"][a]["peak_velocity"] - mean) <= sd, a
    assert law["seed"][40]["peak_velocity"] - law["human"][40]["peak_velocity"] > 200
    assert law["human"][5]["skewness"] > 0.4 > 0.25 > law["human"][40]["skewness"]
    assert len(numbers["human_law"]["human"]) == len(numbers["human_law"]["seed"]) == 50
