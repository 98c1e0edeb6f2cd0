//! The error-controlled stiff solver: RODAS4 (Hairer & Wanner, *Solving ODEs II*, §IV.7), an
//! L-stable, stiffly accurate Rosenbrock method of order 4 with an embedded order-3 error
//! estimate, over one communication step; for tolerances below 1e-7 its fifth-order sibling
//! Rodas5P (Steinebach 2023), which pays off there ([`RODAS5P_BELOW`]).
//!
//! - One analytic Jacobian ([`crate::model::jacobian`]) and one structured factorisation of
//!   `I − hγJ` ([`super::linear`]) per step; six right-hand sides and six solves per step.
//! - The error is measured in the RMS norm of the embedded estimate scaled by
//!   `tolerance · max(nominal, |z|)` per state (the FMU's state nominals), and the step size
//!   follows the standard controller `h·clamp(0.9·err^(-1/4), 0.2, 6)`.
//! - Every communication step ends with a step landing exactly on the communication point; the
//!   step size the controller wanted is carried to the next communication step ([`CarriedStep`])
//!   and dropped, for a fresh starting-step estimate, when the drives change.
//! - Equilibrium shortcut: where the right-hand side is exactly zero the state is an equilibrium
//!   of the held drives and the rest of the communication step costs nothing.
//! - Bounded work: at most [`Settings::max_attempts`] step attempts per communication step, then
//!   [`StepFailure::WorkLimit`] (the FMU answers fmi2Discard and keeps its state).
//!
//! Why RODAS4: L-stability damps the node modes (−8e3 … −5e4 1/s) at any step size and stiff
//! accuracy makes the solution the last stage, so the step can be 100× RK4's. The right-hand
//! side is only Lipschitz at F_v's kink and at the τ switch (§2), so a higher order buys less than
//! on a smooth problem: measured side by side (`benches/solver_cost.rs`, `docs/solver.md`),
//! Rodas5P ([`RODAS5P`]) is dearer and less accurate at the default tolerance 1e-6 and pays off
//! only below 1e-7, where [`integrate`] switches to it; a third-order method stalls near 1e-6 deg
//! (issue 9's ROS3 experiment).
//!
//! A change of a tunable parameter between steps keeps the carried step size; the error test
//! then shrinks it if the new dynamics need it.

use super::StepFailure;
use super::linear::IterationMatrix;
use crate::model::jacobian::{StateJacobian, jacobian};
use crate::model::{self, Drives, Parameters, PlantState, STATE_COUNT};

/// The states as a plain array, z1..z10.
type State = [f64; STATE_COUNT];

/// A stiffly accurate Rosenbrock method with `S` stages in the form of Hairer & Wanner's RODAS
/// code, autonomous case (the drives are constant over the step):
///
/// `(I/(hγ) − J) k_i = f(y + Σ_{j<i} a_ij k_j) + Σ_{j<i} (c_ij/h) k_j`, the solution is the last
/// stage's argument plus `k_S`, and `k_S` is the embedded error estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau<const S: usize> {
    /// Diagonal coefficient γ.
    pub gamma: f64,
    /// Stage arguments a_ij (strictly lower triangular); row S−1 gives the solution with `k_S`.
    pub a: [[f64; S]; S],
    /// Stage couplings c_ij (strictly lower triangular).
    pub c: [[f64; S]; S],
    /// Order of the embedded error estimate (the controller's exponent is 1/(order+1)).
    pub error_order: u32,
}

/// RODAS4's coefficients (Hairer & Wanner's `rodas.f`, METH = 1): order 4(3), six stages,
/// L-stable, stiffly accurate. Stages 5 and 6 take the previous stage's argument plus its `k`.
pub const RODAS4: Tableau<6> = {
    let a5 = [
        1.221_224_509_226_641,
        6.019_134_481_288_629,
        12.537_083_329_320_87,
        -0.687_886_036_105_895,
    ];
    Tableau {
        gamma: 0.25,
        a: [
            [0.0; 6],
            [1.544, 0.0, 0.0, 0.0, 0.0, 0.0],
            [
                0.946_678_528_081_582_6,
                0.255_701_169_898_328_4,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                3.314_825_187_068_521,
                2.896_124_015_972_201,
                0.998_641_913_997_781_7,
                0.0,
                0.0,
                0.0,
            ],
            [a5[0], a5[1], a5[2], a5[3], 0.0, 0.0],
            [a5[0], a5[1], a5[2], a5[3], 1.0, 0.0],
        ],
        c: [
            [0.0; 6],
            [-5.6688, 0.0, 0.0, 0.0, 0.0, 0.0],
            [
                -2.430_093_356_833_875,
                -0.206_359_915_709_191_5,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                -0.107_352_905_815_137_5,
                -9.594_562_251_023_355,
                -20.470_286_148_096_16,
                0.0,
                0.0,
                0.0,
            ],
            [
                7.496_443_313_967_647,
                -10.246_804_314_643_52,
                -33.999_903_528_199_05,
                11.708_908_932_061_6,
                0.0,
                0.0,
            ],
            [
                8.083_246_795_921_522,
                -7.981_132_988_064_893,
                -31.521_594_328_743_71,
                16.319_305_431_231_36,
                -6.058_818_238_834_054,
                0.0,
            ],
        ],
        error_order: 3,
    }
};

/// Rodas5P's coefficients (Steinebach 2023, as in OrdinaryDiffEq.jl): order 5(4), eight stages,
/// L-stable, stiffly accurate; stages 7 and 8 take the previous stage's argument plus its `k`.
/// Used for tolerances below [`RODAS5P_BELOW`].
pub const RODAS5P: Tableau<8> = {
    let a6 = [
        -7.502846399306121,
        2.561846144803919,
        -11.627539656261098,
        -0.18268767659942256,
        0.030198172008377946,
    ];
    Tableau {
        gamma: 0.21193756319429014,
        a: [
            [0.0; 8],
            [3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [
                2.849394379747939,
                0.45842242204463923,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                -6.954028509809101,
                2.489845061869568,
                -10.358996098473584,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                2.8029986275628964,
                0.5072464736228206,
                -0.3988312541770524,
                -0.04721187230404641,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [a6[0], a6[1], a6[2], a6[3], a6[4], 0.0, 0.0, 0.0],
            [a6[0], a6[1], a6[2], a6[3], a6[4], 1.0, 0.0, 0.0],
            [a6[0], a6[1], a6[2], a6[3], a6[4], 1.0, 1.0, 0.0],
        ],
        c: [
            [0.0; 8],
            [-14.155112264123755, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [
                -17.97296035885952,
                -2.859693295451294,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                147.12150275711716,
                -1.41221402718213,
                71.68940251302358,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                165.43517024871676,
                -0.4592823456491126,
                42.90938336958603,
                -5.961986721573306,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                24.854864614690072,
                -3.0009227002832186,
                47.4931110020768,
                5.5814197821558125,
                -0.6610691825249471,
                0.0,
                0.0,
                0.0,
            ],
            [
                30.91273214028599,
                -3.1208243349937974,
                77.79954646070892,
                34.28646028294783,
                -19.097331116725623,
                -28.087943162872662,
                0.0,
                0.0,
            ],
            [
                37.80277123390563,
                -3.2571969029072276,
                112.26918849496327,
                66.9347231244047,
                -40.06618937091002,
                -54.66780262877968,
                -9.48861652309627,
                0.0,
            ],
        ],
        error_order: 4,
    }
};

/// Settings of the error-controlled solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relative tolerance; the error in each state is measured against
    /// `tolerance · max(nominal, |z|)`.
    pub tolerance: f64,
    /// Nominal magnitude of each state (the FMU's state nominals), in the states' units.
    pub nominals: [f64; STATE_COUNT],
    /// Step attempts (accepted and rejected) allowed per communication step.
    pub max_attempts: u32,
    /// |θ| above this at the end of a step fails the step, deg (the RK4 rule).
    pub theta_max: f64,
}

/// Step attempts allowed per communication step by default: about 10 ms of CPU at most, far
/// above the 5–30 a 1 ms step of a saccade needs.
pub const MAX_ATTEMPTS: u32 = 10_000;

/// The step size carried from one communication step to the next, and the drives it was found
/// under (a change of drives starts afresh). Part of the FMU state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarriedStep {
    /// Step size the controller proposed last, s.
    pub step_size: f64,
    /// The drives held over the step that proposed it, g.
    pub drives: Drives,
}

/// Work done over one communication step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Statistics {
    /// Accepted steps.
    pub accepted: u32,
    /// Rejected step attempts.
    pub rejected: u32,
    /// Whether the equilibrium shortcut ended the step.
    pub equilibrium: bool,
    /// Time reached, relative to the start of the communication step, s: the step length
    /// exactly, bit for bit, after a successful step.
    pub reached: f64,
}

/// The result of a successful communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Advanced {
    /// The state at the communication point.
    pub state: PlantState,
    /// The step size to start the next communication step with (`None` when the step was
    /// spent at an equilibrium without one).
    pub carry: Option<CarriedStep>,
    /// The work it took.
    pub statistics: Statistics,
}

/// The plant's right-hand side under the held drives, on plain arrays.
struct Equations<'a> {
    parameters: &'a Parameters,
    drives: &'a Drives,
}

impl Equations<'_> {
    #[inline]
    fn rate(&self, z: &State) -> State {
        model::derivative(self.parameters, &PlantState::from_array(*z), self.drives).to_array()
    }

    fn jacobian(&self, z: &State) -> StateJacobian {
        jacobian(self.parameters, &PlantState::from_array(*z), self.drives).0
    }
}

/// One Rosenbrock step of length `h` from `y` (whose rate is `f0`) with the factorised
/// `w = I − hγJ`: the new state and the embedded error estimate.
fn rosenbrock_step<const S: usize>(
    tableau: &Tableau<S>,
    equations: &Equations,
    w: &IterationMatrix,
    y: &State,
    f0: &State,
    h: f64,
) -> (State, State) {
    let gamma = tableau.gamma;
    let hg = h * gamma;
    let mut k = [[0.0; STATE_COUNT]; S];
    let mut argument = *y;
    for i in 0..S {
        let rate = if i == 0 {
            *f0
        } else {
            argument = *y;
            for (j, kj) in k.iter().enumerate().take(i) {
                let a = tableau.a[i][j];
                if a != 0.0 {
                    for (value, increment) in argument.iter_mut().zip(kj) {
                        *value += a * increment;
                    }
                }
            }
            equations.rate(&argument)
        };
        // (I − hγJ) k_i = hγ f(Y_i) + γ Σ c_ij k_j
        let mut b = rate.map(|r| hg * r);
        for (j, kj) in k.iter().enumerate().take(i) {
            let c = gamma * tableau.c[i][j];
            for (value, increment) in b.iter_mut().zip(kj) {
                *value += c * increment;
            }
        }
        k[i] = w.solve(&b);
    }
    let error = k[S - 1];
    let mut solution = argument;
    for (value, increment) in solution.iter_mut().zip(&error) {
        *value += increment;
    }
    (solution, error)
}

/// RMS norm of `error` scaled by `tolerance · max(nominal, |y|, |y_new|)`.
///
/// The squares are summed globe first, then the two muscles' states in pairs (z3 with z5, z4
/// with z6, z7 with z8, z9 with z10), so that a mirrored run, which exchanges the muscles, sees
/// bit for bit the same norm and takes the same steps.
fn error_norm(settings: &Settings, error: &State, y: &State, y_new: &State) -> f64 {
    let square = |i: usize| {
        let scale = settings.tolerance * settings.nominals[i].max(y[i].abs()).max(y_new[i].abs());
        let ratio = error[i] / scale;
        ratio * ratio
    };
    let sum = square(0)
        + square(1)
        + (square(2) + square(4))
        + (square(3) + square(5))
        + (square(6) + square(7))
        + (square(8) + square(9));
    (sum / STATE_COUNT as f64).sqrt()
}

/// RMS norm of `v` scaled like the error.
fn scaled_norm(settings: &Settings, v: &State, y: &State) -> f64 {
    error_norm(settings, v, y, y)
}

/// Starting step size after a change of drives (Hairer, Nørsett & Wanner, *Solving ODEs I*,
/// §II.4): the step at which an explicit Euler step would move the state by 1 % of its scale,
/// corrected by the second derivative to the method's order, never above `remaining`.
fn starting_step(
    settings: &Settings,
    equations: &Equations,
    y: &State,
    f0: &State,
    order: u32,
    remaining: f64,
) -> f64 {
    let d0 = scaled_norm(settings, y, y);
    let d1 = scaled_norm(settings, f0, y);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(remaining);
    let mut euler = *y;
    for (value, rate) in euler.iter_mut().zip(f0) {
        *value += h0 * rate;
    }
    let f1 = equations.rate(&euler);
    let difference: State = std::array::from_fn(|i| f1[i] - f0[i]);
    let d2 = scaled_norm(settings, &difference, y) / h0;
    let larger = d1.max(d2);
    let h1 = if larger <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / larger).powf(1.0 / f64::from(order + 1))
    };
    (100.0 * h0).min(h1).min(remaining)
}

/// Controller bounds: the step may shrink to 0.2× and grow to 6× per step; safety factor 0.9.
const SHRINK_LIMIT: f64 = 0.2;
const GROWTH_LIMIT: f64 = 6.0;
const SAFETY: f64 = 0.9;

/// Below this tolerance [`integrate`] uses Rodas5P instead of RODAS4: measured on the accuracy
/// scenarios, from 1e-8 down Rodas5P needs about half the steps of RODAS4 for 2-8× smaller
/// errors, while at 1e-6 it is dearer and up to 9× less accurate (`docs/solver.md`).
pub const RODAS5P_BELOW: f64 = 1e-7;

/// Integrates the plant from `state` over `step` seconds with drives held at `drives`, with
/// error control: RODAS4, or Rodas5P for a tolerance below [`RODAS5P_BELOW`]. Pure: returns the
/// new state, the step size to carry and the work done, or why it failed (the caller keeps its
/// state).
///
/// `carried` is the previous communication step's [`Advanced::carry`] (or `None` at the start);
/// it is used when its drives equal `drives`. `start_time` serves only the failure messages.
pub fn integrate(
    parameters: &Parameters,
    state: &PlantState,
    drives: &Drives,
    settings: &Settings,
    carried: Option<CarriedStep>,
    start_time: f64,
    step: f64,
) -> Result<Advanced, StepFailure> {
    if settings.tolerance < RODAS5P_BELOW {
        integrate_with(
            &RODAS5P, parameters, state, drives, settings, carried, start_time, step,
        )
    } else {
        integrate_with(
            &RODAS4, parameters, state, drives, settings, carried, start_time, step,
        )
    }
}

/// [`integrate`] with any stiffly accurate Rosenbrock tableau.
#[allow(clippy::too_many_arguments)]
pub fn integrate_with<const S: usize>(
    tableau: &Tableau<S>,
    parameters: &Parameters,
    state: &PlantState,
    drives: &Drives,
    settings: &Settings,
    carried: Option<CarriedStep>,
    start_time: f64,
    step: f64,
) -> Result<Advanced, StepFailure> {
    let theta_max = settings.theta_max;
    let equations = Equations { parameters, drives };
    let exponent = 1.0 / f64::from(tableau.error_order + 1);
    let mut y = state.to_array();
    let mut statistics = Statistics::default();
    let mut h = carried
        .filter(|c| c.drives == *drives && c.step_size > 0.0 && c.step_size.is_finite())
        .map(|c| c.step_size);
    let mut t = 0.0;
    let mut previous_rejected = false;
    while t < step {
        let f0 = equations.rate(&y);
        if f0.iter().all(|r| *r == 0.0) {
            statistics.equilibrium = true;
            t = step;
            break;
        }
        let remaining = step - t;
        let mut wanted = match h {
            Some(h) => h,
            None => starting_step(
                settings,
                &equations,
                &y,
                &f0,
                tableau.error_order,
                remaining,
            ),
        };
        let j = equations.jacobian(&y);
        loop {
            let attempts = statistics.accepted + statistics.rejected;
            // Land on the communication point: take the remainder when the wanted step reaches
            // it, half of it when the wanted step would leave a sliver.
            let (size, last) = if wanted >= remaining {
                (remaining, true)
            } else if 2.0 * wanted > remaining {
                (0.5 * remaining, false)
            } else {
                (wanted, false)
            };
            let progresses = t + size > t; // false for a vanished or NaN step size
            if attempts >= settings.max_attempts || !progresses {
                return Err(StepFailure::WorkLimit {
                    start_time,
                    reached: start_time + t,
                    attempts,
                    limit: settings.max_attempts,
                    step_size: size,
                });
            }
            let w = IterationMatrix::new(&j, size * tableau.gamma);
            let (y_new, error) = rosenbrock_step(tableau, &equations, &w, &y, &f0, size);
            let err = error_norm(settings, &error, &y, &y_new);
            let finite = err.is_finite() && y_new.iter().all(|v| v.is_finite());
            if finite && err <= 1.0 {
                statistics.accepted += 1;
                y = y_new;
                t = if last { step } else { t + size };
                let mut factor = if err == 0.0 {
                    GROWTH_LIMIT
                } else {
                    (SAFETY * err.powf(-exponent)).clamp(SHRINK_LIMIT, GROWTH_LIMIT)
                };
                if previous_rejected {
                    factor = factor.min(1.0);
                }
                previous_rejected = false;
                let proposal = size * factor;
                // A step shortened to land keeps the longer step it was cut from.
                h = Some(if size < wanted {
                    proposal.max(wanted)
                } else {
                    proposal
                });
                break;
            }
            statistics.rejected += 1;
            previous_rejected = true;
            let factor = if finite {
                (SAFETY * err.powf(-exponent)).clamp(SHRINK_LIMIT, 1.0)
            } else {
                SHRINK_LIMIT
            };
            wanted = size * factor;
        }
    }
    statistics.reached = t;
    // Accepted steps are finite, so only the angle limit remains to check.
    let end = PlantState::from_array(y);
    if end.theta.abs() > theta_max {
        return Err(StepFailure::AngleLimit {
            theta: end.theta,
            time: start_time + step,
            theta_max,
        });
    }
    Ok(Advanced {
        state: end,
        carry: h.map(|step_size| CarriedStep {
            step_size,
            drives: *drives,
        }),
        statistics,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::rk4;

    const NOMINALS: [f64; STATE_COUNT] = [
        10.0, 400.0, 10.0, 400.0, 10.0, 400.0, 20.0, 20.0, 100.0, 100.0,
    ];

    fn settings(tolerance: f64) -> Settings {
        Settings {
            tolerance,
            nominals: NOMINALS,
            max_attempts: MAX_ATTEMPTS,
            theta_max: 90.0,
        }
    }

    /// The seed's pulse-step for a saccade of `amplitude` deg (§4.2), onset at 0, at time `t`.
    fn pulse_step(amplitude: f64, t: f64) -> Drives {
        let a = amplitude.abs();
        let (n0, pulse_end) = (20.6, (10.0 + a) * 1e-3);
        let agonist = if t < pulse_end {
            55.0 + 11.0 * a
        } else {
            n0 + 2.35 * a
        };
        let antagonist = if t < pulse_end + 6e-3 {
            0.5
        } else {
            n0 - 0.74 * a
        };
        if amplitude >= 0.0 {
            Drives {
                muscle1: agonist,
                muscle2: antagonist,
            }
        } else {
            Drives {
                muscle1: antagonist,
                muscle2: agonist,
            }
        }
    }

    /// A run of 1 ms communication steps with carried step sizes; the states at every point.
    fn run(
        parameters: &Parameters,
        tolerance: f64,
        duration: f64,
        drives: impl Fn(f64) -> Drives,
    ) -> (Vec<PlantState>, Statistics) {
        let mut state = parameters.primary_equilibrium();
        let mut carry = None;
        let mut total = Statistics::default();
        let mut states = vec![state];
        let steps = (duration / 1e-3).round() as usize;
        for i in 0..steps {
            let t = i as f64 * 1e-3;
            let advanced = integrate(
                parameters,
                &state,
                &drives(t),
                &settings(tolerance),
                carry,
                t,
                1e-3,
            )
            .unwrap();
            state = advanced.state;
            carry = advanced.carry;
            total.accepted += advanced.statistics.accepted;
            total.rejected += advanced.statistics.rejected;
            states.push(state);
        }
        (states, total)
    }

    /// RK4 at a 1.25 µs substep: far below both solvers' errors, for self-convergence checks.
    fn fine_rk4(duration: f64, drives: impl Fn(f64) -> Drives) -> Vec<PlantState> {
        let parameters = Parameters::ADOPTED;
        let mut state = parameters.primary_equilibrium();
        let mut states = vec![state];
        for i in 0..(duration / 1e-3).round() as usize {
            let t = i as f64 * 1e-3;
            state =
                rk4::integrate(&parameters, &state, &drives(t), t, 1e-3, 1.25e-6, 90.0).unwrap();
            states.push(state);
        }
        states
    }

    fn max_theta_error(a: &[PlantState], b: &[PlantState]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x.theta - y.theta).abs())
            .fold(0.0, f64::max)
    }

    /// Error of θ after `duration` s of the 10 deg pulse from rest in `n` fixed steps of
    /// `tableau`, against a fine RK4 run, on `parameters`.
    fn fixed_step_errors<const S: usize>(
        tableau: &Tableau<S>,
        parameters: Parameters,
        duration: f64,
        counts: &[u32],
    ) -> Vec<f64> {
        let drives = pulse_step(10.0, 0.0);
        let equations = Equations {
            parameters: &parameters,
            drives: &drives,
        };
        // Start 1 ms into the pulse: at rest the node velocities sit on F_v's kink, where the
        // one-sided Jacobian is not the one the antagonist follows, which costs order.
        let rest = parameters.primary_equilibrium();
        let start = rk4::integrate(&parameters, &rest, &drives, 0.0, 1e-3, 5e-7, 90.0).unwrap();
        let reference = rk4::integrate(&parameters, &start, &drives, 0.0, duration, 5e-7, 90.0)
            .unwrap()
            .theta;
        counts
            .iter()
            .map(|n| {
                let h = duration / f64::from(*n);
                let mut y = start.to_array();
                for _ in 0..*n {
                    let w = IterationMatrix::new(&equations.jacobian(&y), h * tableau.gamma);
                    y = rosenbrock_step(tableau, &equations, &w, &y, &equations.rate(&y), h).0;
                }
                (y[0] - reference).abs()
            })
            .collect()
    }

    #[test]
    fn fixed_steps_on_the_stiff_plant_converge_at_least_with_order_four() {
        // h·|λ| from 3 down to 0.7 for the stiffest node mode: the error falls faster than h⁴
        // there (observed ≈ 4.9 and 6.8), as the stiff components are damped exactly.
        let errors = fixed_step_errors(&RODAS4, Parameters::ADOPTED, 4e-3, &[10, 20, 40]);
        for pair in errors.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            assert!(order > 3.8, "order {order}, errors {errors:?}");
        }
    }

    #[test]
    fn classical_orders_show_on_a_non_stiff_plant() {
        // With 100× the node mass the node modes are slow (≈ −80 1/s): the classical orders 4
        // and 5 show cleanly over 10 ms of the pulse.
        let soft = Parameters {
            node_mass: 1e-3,
            ..Parameters::ADOPTED
        };
        for (name, errors, order) in [
            (
                "RODAS4",
                fixed_step_errors(&RODAS4, soft, 1e-2, &[8, 16, 32]),
                4.0,
            ),
            (
                "Rodas5P",
                fixed_step_errors(&RODAS5P, soft, 1e-2, &[8, 16, 32]),
                5.0,
            ),
        ] {
            for pair in errors.windows(2) {
                let observed = (pair[0] / pair[1]).log2();
                assert!(
                    (observed - order).abs() < 0.5,
                    "{name}: order {observed}, errors {errors:?}"
                );
            }
        }
    }

    #[test]
    fn error_falls_as_the_tolerance_shrinks() {
        let parameters = Parameters::ADOPTED;
        let reference = fine_rk4(0.15, |t| pulse_step(20.0, t));
        let errors: Vec<f64> = [1e-4, 1e-6, 1e-8]
            .iter()
            .map(|tol| {
                max_theta_error(
                    &run(&parameters, *tol, 0.15, |t| pulse_step(20.0, t)).0,
                    &reference,
                )
            })
            .collect();
        assert!(errors[0] > 10.0 * errors[1], "{errors:?}");
        assert!(errors[1] > 10.0 * errors[2], "{errors:?}");
        assert!(errors[1] < 1e-6, "{errors:?}");
    }

    #[test]
    fn rest_stays_exactly_at_rest_and_costs_no_step() {
        let parameters = Parameters::ADOPTED;
        let rest = parameters.primary_equilibrium();
        let advanced = integrate(
            &parameters,
            &rest,
            &Drives::primary(&parameters),
            &settings(1e-6),
            None,
            0.0,
            2.0,
        )
        .unwrap();
        assert_eq!(advanced.state, rest);
        assert!(advanced.statistics.equilibrium);
        assert_eq!(
            advanced.statistics.accepted + advanced.statistics.rejected,
            0
        );
        assert_eq!(advanced.carry, None);
    }

    #[test]
    fn saccades_return_to_an_exact_equilibrium_only_through_the_shortcut() {
        // Away from rest the shortcut must not fire: a saccade's step does real work.
        let parameters = Parameters::ADOPTED;
        let advanced = integrate(
            &parameters,
            &parameters.primary_equilibrium(),
            &pulse_step(10.0, 0.0),
            &settings(1e-6),
            None,
            0.0,
            1e-3,
        )
        .unwrap();
        assert!(!advanced.statistics.equilibrium);
        assert!(advanced.statistics.accepted > 0);
    }

    #[test]
    fn mirrored_saccade_is_the_mirror_image() {
        let parameters = Parameters::ADOPTED;
        let mirrored_parameters = parameters.mirrored();
        let (right, _) = run(&parameters, 1e-6, 0.15, |t| pulse_step(30.0, t));
        let (left, _) = run(&mirrored_parameters, 1e-6, 0.15, |t| pulse_step(-30.0, t));
        for (r, l) in right.iter().zip(&left) {
            let m = r.mirrored().to_array();
            for (i, (a, b)) in m.iter().zip(l.to_array()).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-9 * NOMINALS[i],
                    "z{}: {a} vs {b}",
                    i + 1
                );
            }
        }
        assert!(right.last().unwrap().theta > 25.0);
    }

    #[test]
    fn every_step_lands_exactly_on_the_communication_point() {
        let parameters = Parameters::ADOPTED;
        let mut state = parameters.primary_equilibrium();
        let mut carry = None;
        let mut t = 0.0;
        for step in [1e-3, 0.7e-3 + 1e-3 / 3.0, 1e-5, 3.3e-3, 1e-3 / 7.0, 0.05] {
            let advanced = integrate(
                &parameters,
                &state,
                &pulse_step(20.0, t),
                &settings(1e-6),
                carry,
                t,
                step,
            )
            .unwrap();
            assert_eq!(advanced.statistics.reached, step);
            state = advanced.state;
            carry = advanced.carry;
            t += step;
        }
    }

    #[test]
    fn the_step_size_is_carried_and_reset_when_the_drives_change() {
        let parameters = Parameters::ADOPTED;
        let drives = pulse_step(20.0, 0.0);
        let first = integrate(
            &parameters,
            &parameters.primary_equilibrium(),
            &drives,
            &settings(1e-6),
            None,
            0.0,
            1e-3,
        )
        .unwrap();
        let carry = first.carry.unwrap();
        assert_eq!(carry.drives, drives);
        assert!(carry.step_size > 0.0);
        let next = |carried| {
            integrate(
                &parameters,
                &first.state,
                &drives,
                &settings(1e-6),
                carried,
                1e-3,
                1e-3,
            )
            .unwrap()
        };
        // Carried: a different start than from scratch, and no more work.
        let carried = next(Some(carry));
        let fresh = next(None);
        assert_ne!(carried, fresh);
        let work = |a: &Advanced| a.statistics.accepted + a.statistics.rejected;
        assert!(work(&carried) <= work(&fresh), "{carried:?} vs {fresh:?}");
        // A carried step found under other drives is dropped: exactly the fresh start.
        let stale = CarriedStep {
            drives: Drives::primary(&parameters),
            ..carry
        };
        assert_eq!(next(Some(stale)), fresh);
    }

    #[test]
    fn work_per_communication_step_is_bounded() {
        let parameters = Parameters::ADOPTED;
        let state = parameters.primary_equilibrium();
        let drives = pulse_step(40.0, 0.0);
        let bounded = Settings {
            max_attempts: 3,
            ..settings(1e-6)
        };
        let result = integrate(&parameters, &state, &drives, &bounded, None, 0.5, 1e-3);
        assert!(
            matches!(
                result,
                Err(StepFailure::WorkLimit {
                    attempts: 3,
                    limit: 3,
                    ..
                })
            ),
            "{result:?}"
        );
        // An unreachable tolerance ends in the same bounded failure, not in a hang.
        let impossible = settings(1e-30);
        let result = integrate(&parameters, &state, &drives, &impossible, None, 0.5, 1e-3);
        assert!(
            matches!(result, Err(StepFailure::WorkLimit { attempts, .. }) if attempts <= MAX_ATTEMPTS),
            "{result:?}"
        );
        // A non-finite state is caught by the error test and ends the same way.
        let broken = PlantState {
            node1_dot: f64::INFINITY,
            ..state
        };
        let result = integrate(
            &parameters,
            &broken,
            &drives,
            &settings(1e-6),
            None,
            0.5,
            1e-3,
        );
        assert!(
            matches!(result, Err(StepFailure::WorkLimit { .. })),
            "{result:?}"
        );
    }

    #[test]
    fn angle_beyond_theta_max_is_rejected() {
        let parameters = Parameters::ADOPTED;
        let result = integrate(
            &parameters,
            &parameters.primary_equilibrium(),
            &pulse_step(40.0, 0.0),
            &Settings {
                theta_max: 2.0,
                ..settings(1e-6)
            },
            None,
            0.0,
            0.03,
        );
        assert!(
            matches!(result, Err(StepFailure::AngleLimit { .. })),
            "{result:?}"
        );
    }

    #[test]
    fn a_saccade_needs_far_fewer_steps_than_rk4_substeps() {
        // 40 deg, 0.2 s at 1 ms: RK4 takes 100 substeps per communication step (20 000).
        let parameters = Parameters::ADOPTED;
        let (_, work) = run(&parameters, 1e-6, 0.2, |t| pulse_step(40.0, t));
        assert!(
            work.accepted + work.rejected < 2_000,
            "{} accepted, {} rejected",
            work.accepted,
            work.rejected
        );
    }
}
