//! rk4 against rosenbrock (both through the plant's `advance`, the FMU's path), side by side in
//! one run: cost per simulated second, max θ error
//! against the independent reference, the slowest 1 ms communication step, and the cost of a
//! step at rest; plus the default rk4 against a straight-line RK4 loop.
//!
//! Workload: `tests/data/solver_reference.csv`, scenario `issue` (rest, then the seed's
//! pulse-steps to +10, −20, +30, +40 deg; 2 s at 1 ms communication steps; reference: SciPy
//! Radau at rtol 1e-12). Variants run interleaved in every round; every communication step's
//! time is the minimum over the rounds, the cost of the workload their sum and the slowest step
//! their maximum, so load from other processes on a shared machine only inflates samples that
//! are then discarded.
//!
//! `cargo bench --bench solver_cost` (no FMU needed).

use std::hint::black_box;
use std::time::Instant;

use eye::Plant;
use eye::model::{self, Drives, Parameters, PlantState, STATE_COUNT};
use eye::solver::rosenbrock::{self, CarriedStep, RODAS4, RODAS5P, Settings, Tableau};
use eye::solver::{Integrator, StepFailure};

const STEP: f64 = 1e-3;
const ROUNDS: usize = 15;
/// Steps at rest per timed batch, and batches per round (the rest cost is the fastest batch).
const REST_STEPS: usize = 100;
const REST_BATCHES: usize = 20;

struct Workload {
    drives: Vec<Drives>,
    theta: Vec<f64>,
}

fn workload() -> Workload {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/solver_reference.csv"
    );
    let text = std::fs::read_to_string(path).expect("tests/data/solver_reference.csv");
    let mut w = Workload {
        drives: Vec::new(),
        theta: Vec::new(),
    };
    for line in text.lines().filter(|l| l.starts_with("issue,")) {
        let f: Vec<f64> = line
            .split(',')
            .skip(2)
            .map(|x| x.parse().unwrap())
            .collect();
        w.drives.push(Drives {
            muscle1: f[0],
            muscle2: f[1],
        });
        w.theta.push(f[2]);
    }
    w
}

/// A communication-step integrator under test, with whatever state it carries.
trait Stepper {
    fn advance(&mut self, state: &PlantState, drives: &Drives, t: f64) -> PlantState;
    /// Internal steps (accepted, rejected) so far.
    fn work(&self) -> (u64, u64) {
        (0, 0)
    }
}

/// The FMU's own path (the plant's `advance`, what fmi2DoStep calls on its copy of the model,
/// minus the C ABI that `benches/step_cost.rs` measures): `solver` and `tolerance` as given.
struct FmuPath(Plant);

impl FmuPath {
    fn new(integrator: Integrator, tolerance: f64) -> Self {
        let mut plant = <Plant as fmi2::Model>::new();
        plant.solver.integrator = integrator;
        plant.solver.tolerance = tolerance;
        FmuPath(plant)
    }
}

impl Stepper for FmuPath {
    fn advance(&mut self, state: &PlantState, drives: &Drives, t: f64) -> PlantState {
        self.0.state = *state;
        self.0.drives = *drives;
        self.0.advance(t, STEP).unwrap();
        self.0.state
    }
}

/// RK4 written out as one loop on plain arrays, the yardstick for the layered rk4.
struct StraightLineRk4;
impl Stepper for StraightLineRk4 {
    fn advance(&mut self, state: &PlantState, drives: &Drives, _t: f64) -> PlantState {
        let p = Parameters::ADOPTED;
        let f = |z: &[f64; STATE_COUNT]| {
            model::derivative(&p, &PlantState::from_array(*z), drives).to_array()
        };
        let n = 100;
        let h = STEP / n as f64;
        let mut z = state.to_array();
        for _ in 0..n {
            let k1 = f(&z);
            let k2 = f(&std::array::from_fn(|i| z[i] + 0.5 * h * k1[i]));
            let k3 = f(&std::array::from_fn(|i| z[i] + 0.5 * h * k2[i]));
            let k4 = f(&std::array::from_fn(|i| z[i] + h * k3[i]));
            for i in 0..STATE_COUNT {
                z[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
        }
        PlantState::from_array(z)
    }
}

/// The solver module called directly with any tableau (and its step counts).
struct Rosenbrock<const S: usize> {
    tableau: &'static Tableau<S>,
    settings: Settings,
    carry: Option<CarriedStep>,
    accepted: u64,
    rejected: u64,
}

impl<const S: usize> Rosenbrock<S> {
    fn new(tableau: &'static Tableau<S>, tolerance: f64) -> Self {
        Rosenbrock {
            tableau,
            settings: Settings {
                tolerance,
                nominals: eye::variables::CONTINUOUS_STATES.map(|s| s.nominal),
                max_attempts: rosenbrock::MAX_ATTEMPTS,
                theta_max: 90.0,
            },
            carry: None,
            accepted: 0,
            rejected: 0,
        }
    }
}

impl<const S: usize> Stepper for Rosenbrock<S> {
    fn advance(&mut self, state: &PlantState, drives: &Drives, t: f64) -> PlantState {
        let advanced: Result<_, StepFailure> = rosenbrock::integrate_with(
            self.tableau,
            &Parameters::ADOPTED,
            state,
            drives,
            &self.settings,
            self.carry,
            t,
            STEP,
        );
        let advanced = advanced.unwrap();
        self.carry = advanced.carry;
        self.accepted += u64::from(advanced.statistics.accepted);
        self.rejected += u64::from(advanced.statistics.rejected);
        advanced.state
    }
    fn work(&self) -> (u64, u64) {
        (self.accepted, self.rejected)
    }
}

struct Variant {
    name: &'static str,
    make: Box<dyn Fn() -> Box<dyn Stepper>>,
    /// Per step: minimum seconds over the rounds.
    step_minima: Vec<f64>,
    /// Per batch of every round: seconds per rest step.
    rest: Vec<f64>,
    max_error: f64,
    work: (u64, u64),
}

fn run(variant: &mut Variant, w: &Workload) {
    let mut stepper = (variant.make)();
    let mut state = Parameters::ADOPTED.primary_equilibrium();
    let mut max_error: f64 = 0.0;
    for k in 0..w.drives.len() - 1 {
        let start = Instant::now();
        state = stepper.advance(black_box(&state), &w.drives[k], k as f64 * STEP);
        let elapsed = start.elapsed().as_secs_f64();
        variant.step_minima[k] = variant.step_minima[k].min(elapsed);
        max_error = max_error.max((state.theta - w.theta[k + 1]).abs());
    }
    variant.max_error = max_error;
    variant.work = stepper.work();
    // At rest: the primary position under the primary drives.
    let mut stepper = (variant.make)();
    let rest = Parameters::ADOPTED.primary_equilibrium();
    let drives = Drives::primary(&Parameters::ADOPTED);
    let mut state = rest;
    for batch in 0..REST_BATCHES {
        let start = Instant::now();
        for k in 0..REST_STEPS {
            let t = (batch * REST_STEPS + k) as f64 * STEP;
            state = stepper.advance(black_box(&state), &drives, t);
        }
        variant
            .rest
            .push(start.elapsed().as_secs_f64() / REST_STEPS as f64);
    }
    assert_eq!(state, rest);
}

/// Seconds for one factorisation and six solves of `I − hγJ` (one RODAS4 step's linear algebra),
/// structured and dense LU, at a state in the middle of a 40 deg saccade: minima of 150
/// alternating batches.
fn linear_algebra_cost() -> (f64, f64) {
    use eye::solver::linear::IterationMatrix;
    use nalgebra::{SMatrix, SVector};
    let p = Parameters::ADOPTED;
    let state = PlantState {
        theta: 20.0,
        theta_dot: 700.0,
        node1: 27.0,
        node1_dot: 650.0,
        node2: 14.0,
        node2_dot: 720.0,
        tendon_force1: 60.0,
        tendon_force2: 5.0,
        activation1: 400.0,
        activation2: 2.0,
    };
    let drives = Drives {
        muscle1: 495.0,
        muscle2: 0.5,
    };
    let (j, _) = model::jacobian::jacobian(&p, &state, &drives);
    let g = 1e-4 * RODAS4.gamma;
    let b = [1.0; STATE_COUNT];
    const REPEATS: usize = 2_000;
    let (mut structured, mut dense) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..10 * ROUNDS {
        let start = Instant::now();
        for _ in 0..REPEATS {
            let w = IterationMatrix::new(black_box(&j), black_box(g));
            let mut x = b;
            for _ in 0..6 {
                x = w.solve(black_box(&x));
            }
            black_box(x);
        }
        structured = structured.min(start.elapsed().as_secs_f64() / REPEATS as f64);
        let start = Instant::now();
        for _ in 0..REPEATS {
            let jm = black_box(&j);
            let g = black_box(g);
            let w = SMatrix::<f64, STATE_COUNT, STATE_COUNT>::from_fn(|r, c| {
                f64::from(u8::from(r == c)) - g * jm[r][c]
            })
            .lu();
            let mut x = SVector::from(b);
            for _ in 0..6 {
                x = w.solve(black_box(&x)).unwrap();
            }
            black_box(x);
        }
        dense = dense.min(start.elapsed().as_secs_f64() / REPEATS as f64);
    }
    (structured, dense)
}

fn minimum(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return; // `cargo test --benches` asks for the list of benchmarks.
    }
    let w = workload();
    let steps = w.drives.len() - 1;
    let duration = steps as f64 * STEP;
    let variant = |name: &'static str, make: Box<dyn Fn() -> Box<dyn Stepper>>| Variant {
        name,
        make,
        step_minima: vec![f64::INFINITY; steps],
        rest: Vec::new(),
        max_error: 0.0,
        work: (0, 0),
    };
    let mut variants = vec![
        variant(
            "rk4 (default, 10 us)",
            Box::new(|| Box::new(FmuPath::new(Integrator::Rk4, 1e-6))),
        ),
        variant("straight-line RK4", Box::new(|| Box::new(StraightLineRk4))),
        variant(
            "rosenbrock tol 1e-4",
            Box::new(|| Box::new(FmuPath::new(Integrator::Rosenbrock, 1e-4))),
        ),
        variant(
            "rosenbrock tol 1e-6",
            Box::new(|| Box::new(FmuPath::new(Integrator::Rosenbrock, 1e-6))),
        ),
        variant(
            "rosenbrock tol 1e-8",
            Box::new(|| Box::new(FmuPath::new(Integrator::Rosenbrock, 1e-8))),
        ),
        variant(
            "RODAS4 direct 1e-6",
            Box::new(|| Box::new(Rosenbrock::new(&RODAS4, 1e-6))),
        ),
        variant(
            "RODAS4 direct 1e-8",
            Box::new(|| Box::new(Rosenbrock::new(&RODAS4, 1e-8))),
        ),
        variant(
            "Rodas5P direct 1e-6",
            Box::new(|| Box::new(Rosenbrock::new(&RODAS5P, 1e-6))),
        ),
        variant(
            "Rodas5P direct 1e-8",
            Box::new(|| Box::new(Rosenbrock::new(&RODAS5P, 1e-8))),
        ),
    ];
    // Warm-up round, not counted.
    for v in variants.iter_mut() {
        run(v, &w);
        v.rest.clear();
        v.step_minima.fill(f64::INFINITY);
    }
    for _ in 0..ROUNDS {
        for v in variants.iter_mut() {
            run(v, &w);
        }
    }
    let cost = |v: &Variant| v.step_minima.iter().sum::<f64>() / duration;
    let rk4_cost = cost(&variants[0]);
    let rk4_slowest = variants[0].step_minima.iter().copied().fold(0.0, f64::max);
    let rk4_rest = minimum(&variants[0].rest);
    println!(
        "eye plant, workload `issue` of tests/data/solver_reference.csv ({duration} s, {steps} steps \
         of 1 ms), minima of {ROUNDS} interleaved rounds"
    );
    println!(
        "{:<22} {:>11} {:>8} {:>14} {:>12} {:>8} {:>10} {:>8} {:>15}",
        "variant",
        "us/sim s",
        "vs rk4",
        "max |dtheta|",
        "slowest us",
        "vs rk4",
        "rest us",
        "vs rk4",
        "steps (rej.)"
    );
    for v in &variants {
        let cost = cost(v);
        let slowest = v.step_minima.iter().copied().fold(0.0, f64::max);
        let rest = minimum(&v.rest);
        let work = if v.work.0 > 0 {
            format!("{} ({})", v.work.0, v.work.1)
        } else {
            "-".to_owned()
        };
        println!(
            "{:<22} {:>11.1} {:>8.3} {:>14.2e} {:>12.2} {:>8.3} {:>10.4} {:>8.4} {:>15}",
            v.name,
            cost * 1e6,
            cost / rk4_cost,
            v.max_error,
            slowest * 1e6,
            slowest / rk4_slowest,
            rest * 1e6,
            rest / rk4_rest,
            work
        );
    }
    let straight = cost(&variants[1]);
    println!(
        "rk4 (default) / straight-line RK4 cost: {:.3} (target <= 1.2)",
        rk4_cost / straight
    );
    println!(
        "rk4 / rosenbrock tol 1e-6 cost: {:.1}x (target >= 10x at <= 1e-6 deg)",
        rk4_cost / cost(&variants[3])
    );
    let (structured, dense) = linear_algebra_cost();
    println!(
        "one step's linear algebra (factorise + 6 solves): structured {:.0} ns, dense LU {:.0} ns, \
         dense / structured {:.1}",
        structured * 1e9,
        dense * 1e9,
        dense / structured
    );
}
