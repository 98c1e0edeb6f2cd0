//! Both integrators against the independent reference of `tests/data/solver_reference.csv`
//! (SciPy Radau at rtol 1e-12 on the Python implementation of the equations, cross-checked with
//! DOP853; regenerate with `tests/python/solver_reference.py`): saccades of 10-40 deg both ways
//! from the seed's pulse-steps, and random piecewise-constant drives, at 1 ms communication
//! steps.

use eye::model::{Drives, Parameters};
use eye::solver::{self, rosenbrock};

/// One communication point of a reference scenario.
struct Point {
    /// Drives held over the step that starts here, g.
    drives: Drives,
    theta: f64,
    theta_dot: f64,
}

const STEP: f64 = 1e-3;

fn scenarios() -> Vec<(String, Vec<Point>)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/solver_reference.csv"
    );
    let text = std::fs::read_to_string(path).expect("tests/data/solver_reference.csv");
    let mut scenarios: Vec<(String, Vec<Point>)> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let fields: Vec<&str> = line.split(',').collect();
        let number = |i: usize| fields[i].parse::<f64>().expect(line);
        let point = Point {
            drives: Drives {
                muscle1: number(2),
                muscle2: number(3),
            },
            theta: number(4),
            theta_dot: number(5),
        };
        match scenarios.last_mut() {
            Some((name, points)) if name == fields[0] => {
                assert_eq!(fields[1].parse::<usize>().unwrap(), points.len());
                points.push(point);
            }
            _ => scenarios.push((fields[0].to_owned(), vec![point])),
        }
    }
    assert_eq!(scenarios.len(), 3, "issue, mirror, random");
    scenarios
}

fn rosenbrock_settings(tolerance: f64) -> rosenbrock::Settings {
    rosenbrock::Settings {
        tolerance,
        nominals: eye::variables::CONTINUOUS_STATES.map(|s| s.nominal),
        max_attempts: rosenbrock::MAX_ATTEMPTS,
        theta_max: 90.0,
    }
}

/// Largest |θ − θ_ref| (deg) and |θ̇ − θ̇_ref| (deg/s) over a scenario, with `advance`
/// integrating one communication step.
fn max_errors(
    points: &[Point],
    mut advance: impl FnMut(&eye::model::PlantState, &Drives, f64) -> eye::model::PlantState,
) -> (f64, f64) {
    let parameters = Parameters::ADOPTED;
    let mut state = parameters.primary_equilibrium();
    let (mut theta, mut theta_dot) = (0.0_f64, 0.0_f64);
    for (k, pair) in points.windows(2).enumerate() {
        state = advance(&state, &pair[0].drives, k as f64 * STEP);
        theta = theta.max((state.theta - pair[1].theta).abs());
        theta_dot = theta_dot.max((state.theta_dot - pair[1].theta_dot).abs());
    }
    (theta, theta_dot)
}

fn rosenbrock_errors(points: &[Point], tolerance: f64) -> (f64, f64) {
    let parameters = Parameters::ADOPTED;
    let settings = rosenbrock_settings(tolerance);
    let mut carry = None;
    max_errors(points, |state, drives, t| {
        let advanced =
            rosenbrock::integrate(&parameters, state, drives, &settings, carry, t, STEP).unwrap();
        carry = advanced.carry;
        advanced.state
    })
}

#[test]
fn the_reference_reaches_40_degrees_both_ways() {
    let scenarios = scenarios();
    let theta = |name: &str| -> Vec<f64> {
        let (_, points) = scenarios.iter().find(|(n, _)| n == name).unwrap();
        points.iter().map(|p| p.theta).collect()
    };
    let issue = theta("issue");
    let mirror = theta("mirror");
    assert!(issue.iter().copied().fold(f64::MIN, f64::max) > 38.0);
    assert!(issue.iter().copied().fold(f64::MAX, f64::min) < -18.0);
    assert!(mirror.iter().copied().fold(f64::MAX, f64::min) < -38.0);
    assert_eq!(issue.len(), 2001);
}

#[test]
fn rosenbrock_at_tolerance_1e_6_matches_the_reference() {
    for (name, points) in scenarios() {
        let (theta, theta_dot) = rosenbrock_errors(&points, 1e-6);
        assert!(theta < 1e-6, "{name}: max theta error {theta:e} deg");
        assert!(
            theta_dot < 1e-3,
            "{name}: max theta_dot error {theta_dot:e} deg/s"
        );
    }
}

#[test]
fn rosenbrock_error_falls_as_the_tolerance_shrinks() {
    for (name, points) in scenarios() {
        let errors: Vec<f64> = [1e-4, 1e-6, 1e-8]
            .iter()
            .map(|tolerance| rosenbrock_errors(&points, *tolerance).0)
            .collect();
        // Measured (issue, mirror, random): 8e-6/7e-6/3e-5, 6e-8/9e-8/4e-7, and at 1e-8
        // (Rodas5P) 1.3e-9/1.0e-9/2.1e-9 deg.
        assert!(
            errors[0] > 5.0 * errors[1] && errors[1] > 5.0 * errors[2],
            "{name}: {errors:?}"
        );
        assert!(errors[0] < 1e-4 && errors[2] < 1e-8, "{name}: {errors:?}");
    }
}

#[test]
fn rk4_at_the_default_substep_matches_the_reference() {
    let parameters = Parameters::ADOPTED;
    let substep = eye::SolverSettings::DEFAULT.rk4_substep;
    for (name, points) in scenarios() {
        let (theta, theta_dot) = max_errors(&points, |state, drives, t| {
            solver::integrate(&parameters, state, drives, t, STEP, substep, 90.0).unwrap()
        });
        assert!(theta < 1e-6, "{name}: max theta error {theta:e} deg");
        assert!(
            theta_dot < 1e-3,
            "{name}: max theta_dot error {theta_dot:e} deg/s"
        );
    }
}
