"""The `solver` and `tolerance` parameters as users meet them, through fmpy and the package:
rosenbrock against the independent reference of tests/data/solver_reference.csv (SciPy Radau at
rtol 1e-12 on reference.py, written by solver_reference.py), fmpy's relative_tolerance reaching
the FMU through fmi2SetupExperiment (the stricter tolerance wins), and the package choosing the
solver by its item name."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "solver_reference.csv"
STEP = 1e-3


def scenario(name: str):
    """(N1, N2) held over each 1 ms step and (theta, theta_dot) at each communication point."""
    rows = [line.split(",") for line in REFERENCE.read_text().splitlines()
            if line.startswith(name + ",")]
    data = np.array([[float(x) for x in row[2:]] for row in rows])
    return data[:, 0], data[:, 1], data[:, 2], data[:, 3]


def input_table(n1: np.ndarray, n2: np.ndarray) -> np.ndarray:
    """fmpy input signals, piecewise constant: each switch is two rows at the same time."""
    rows = [(0.0, n1[0], n2[0])]
    for k in range(1, len(n1)):
        if n1[k] != n1[k - 1] or n2[k] != n2[k - 1]:
            t = round(k * STEP, 12)
            rows += [(t, n1[k - 1], n2[k - 1]), (t, n1[k], n2[k])]
    rows.append((round((len(n1) - 1) * STEP, 12), n1[-1], n2[-1]))
    return np.array(rows, dtype=[("time", np.float64), ("N1", np.float64), ("N2", np.float64)])


def simulate(fmu_path, name: str, start_values: dict, relative_tolerance=None):
    from fmpy import simulate_fmu
    n1, n2, theta, theta_dot = scenario(name)
    result = simulate_fmu(str(fmu_path), stop_time=(len(n1) - 1) * STEP, output_interval=STEP,
                          input=input_table(n1, n2), start_values=start_values,
                          relative_tolerance=relative_tolerance,
                          output=["theta", "theta_dot"])
    assert len(result) == len(theta)
    return result, theta, theta_dot


def test_the_solver_is_an_enumeration_with_rk4_the_default(model_description):
    variable = next(v for v in model_description.modelVariables if v.name == "solver")
    assert variable.type == "Enumeration" and variable.variability == "fixed"
    assert variable.start == "1"
    items = [item.name for item in variable.declaredType.items]
    assert items == ["rk4", "rosenbrock"]
    tolerance = next(v for v in model_description.modelVariables if v.name == "tolerance")
    assert float(tolerance.start) == 1e-6 and tolerance.variability == "fixed"


@pytest.mark.parametrize("name", ["issue", "mirror", "random"])
def test_rosenbrock_matches_the_independent_reference(fmu_path, name):
    result, theta, theta_dot = simulate(fmu_path, name, {"solver": 2})
    assert np.max(np.abs(result["theta"] - theta)) < 1e-6
    assert np.max(np.abs(result["theta_dot"] - theta_dot)) < 1e-3


def test_fmpy_relative_tolerance_tightens_a_loose_parameter(fmu_path):
    loose, theta, _ = simulate(fmu_path, "issue", {"solver": 2, "tolerance": 1e-3})
    tightened, _, _ = simulate(fmu_path, "issue", {"solver": 2, "tolerance": 1e-3},
                               relative_tolerance=1e-8)
    tight, _, _ = simulate(fmu_path, "issue", {"solver": 2, "tolerance": 1e-8})
    loose_error = np.max(np.abs(loose["theta"] - theta))
    tight_error = np.max(np.abs(tightened["theta"] - theta))
    assert loose_error > 100 * tight_error
    assert tight_error < 1e-8
    np.testing.assert_array_equal(tightened["theta"], tight["theta"])
    # A looser tolerance from the master does not loosen the parameter.
    looser, _, _ = simulate(fmu_path, "issue", {"solver": 2, "tolerance": 1e-8},
                            relative_tolerance=1e-3)
    np.testing.assert_array_equal(looser["theta"], tight["theta"])


def test_the_package_sets_the_solver_by_name(fmus):
    from oculomotor_fmu.parameters import ParameterSpace, parse_assignment
    space = ParameterSpace.of(fmus)
    parameter, values = parse_assignment(space, "eye.solver=rk4,rosenbrock")
    assert parameter.name == "solver" and values == ["rk4", "rosenbrock"]
    assert [parameter.to_fmi(v) for v in values] == [1, 2]
    _, values = parse_assignment(space, "eye.tolerance=1e-4,1e-8")
    assert values == [1e-4, 1e-8]


def test_a_coupled_saccade_with_either_solver(fmus):
    """saccade_generator.fmu driving eye.fmu (the package's master): rk4 and rosenbrock give
    the same saccade to well within the tolerance."""
    from oculomotor_fmu.master import CoupledSaccade
    theta = {}
    for solver in ("rk4", "rosenbrock"):
        master = CoupledSaccade(fmus)
        try:
            theta[solver] = master.run(10.0, plant={"solver": solver})["theta"]
        finally:
            master.close()
    assert np.max(np.abs(theta["rk4"] - theta["rosenbrock"])) < 1e-6


def test_the_reference_file_is_what_solver_reference_py_computes():
    """The committed reference is the script's output: drives exactly, and the first 120 ms of
    every scenario recomputed here (with the script's cross-check method, DOP853) to 1e-9 deg."""
    import solver_reference
    import reference as ref
    for name, (segments, _) in solver_reference.SCENARIOS.items():
        n1, n2, theta, theta_dot = scenario(name)
        times = np.round(np.arange(len(n1)) * STEP, 12)
        expected_n1, expected_n2 = segments.sample(times)
        np.testing.assert_array_equal(n1, expected_n1)
        np.testing.assert_array_equal(n2, expected_n2)
        head = times[:121]
        z = ref.simulate_reference(head, segments, method="DOP853", rtol=1e-13, atol=1e-13)
        assert np.max(np.abs(z[:, 0] - theta[:121])) < 1e-9, name
        assert np.max(np.abs(z[:, 1] - theta_dot[:121])) < 1e-6, name
