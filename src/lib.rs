//! `eye`: the horizontal eye plant of `docs/model.md` as an FMI 2.0 co-simulation FMU.
//!
//! - [`model`]: the physics (pure, safe Rust; no FMI).
//! - [`solver`]: fixed-step RK4 over one communication step.
//! - [`variables`]: the FMU's variable table, the single source of truth for the interface.
//! - This file wires the plant into the shared FMI layer ([`fmi2`]) and exports the fmi2* symbols.

pub mod model;
pub mod solver;
pub mod variables;

use fmi2::{Log, ModelInfo, Outcome};

use model::{Drives, Parameters, PlantState};
use solver::StepFailure;

/// Settings of the integrator and of the step-failure check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// Largest RK4 substep, s (model.md §8).
    pub rk4_substep: f64,
    /// |θ| above this ends a step with failure, deg (table 4.1).
    pub theta_max: f64,
}

impl SolverSettings {
    /// Defaults: 10 µs substep (5× below the 40 deg stability limit), 90 deg limit.
    pub const DEFAULT: SolverSettings = SolverSettings {
        rk4_substep: 1e-5,
        theta_max: 90.0,
    };
}

/// Why the plant refused to initialize or to step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// A communication step failed; the caller keeps the state before it.
    #[error(transparent)]
    Step(#[from] StepFailure),
    /// The parameters give no finite primary-position equilibrium.
    #[error("the primary-position equilibrium is not finite for these parameters: {0:?}")]
    NonFiniteEquilibrium(PlantState),
}

/// The whole plant instance: parameters, solver settings, inputs held over the step, state.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// Physical parameters (table 4.1).
    pub parameters: Parameters,
    /// Integrator settings.
    pub solver: SolverSettings,
    /// Neural drives N1, N2 in force, g.
    pub drives: Drives,
    /// The 10 states.
    pub state: PlantState,
    /// Whether the first negative tendon force has been reported (model.md §2: warn once).
    negative_tendon_reported: bool,
}

impl Plant {
    /// The largest RK4 substep that is stable at the primary position, s: the stiffest rest mode
    /// is the lengthening node, λ ≈ −(B_m + k_ecc·N0)/M, and RK4 is stable for h·|λ| < 2.785
    /// (model.md §7).
    pub fn rest_stability_limit(&self) -> f64 {
        let p = &self.parameters;
        2.785 * p.node_mass / (p.muscle_viscosity + p.eccentric_slope * p.primary_drive)
    }

    /// Integrates one communication step in place (the FMI layer calls this on a copy).
    pub fn advance(&mut self, time: f64, step: f64) -> Result<(), StepFailure> {
        self.state = solver::integrate(
            &self.parameters,
            &self.state,
            &self.drives,
            time,
            step,
            self.solver.rk4_substep,
            self.solver.theta_max,
        )?;
        Ok(())
    }
}

impl fmi2::Model for Plant {
    type Error = PlantError;

    fn info() -> &'static ModelInfo<Self> {
        &variables::INFO
    }

    fn new() -> Self {
        let parameters = Parameters::ADOPTED;
        Plant {
            parameters,
            solver: SolverSettings::DEFAULT,
            drives: Drives::primary(&parameters),
            state: parameters.primary_equilibrium(),
            negative_tendon_reported: false,
        }
    }

    fn update_initial_values(&mut self) {
        self.state = self.parameters.primary_equilibrium();
    }

    fn exit_initialization(&mut self, log: &dyn Log) -> Result<Outcome, PlantError> {
        self.state = self.parameters.primary_equilibrium();
        if !self.state.is_finite() {
            return Err(PlantError::NonFiniteEquilibrium(self.state));
        }
        log.event(&format!(
            "initial state: primary-position equilibrium, tendon tension T0 = {} gf",
            self.state.tendon_force1
        ));
        let limit = self.rest_stability_limit();
        if self.solver.rk4_substep > limit {
            log.warning(&format!(
                "rk4_substep = {} s exceeds the RK4 stability limit at rest ({limit:.3e} s); \
                 steps will blow up and be discarded",
                self.solver.rk4_substep
            ));
            return Ok(Outcome::Warning);
        }
        Ok(Outcome::Ok)
    }

    fn do_step(&mut self, time: f64, step: f64, log: &dyn Log) -> Result<Outcome, PlantError> {
        self.advance(time, step)?;
        let state = &self.state;
        if !self.negative_tendon_reported
            && (state.tendon_force1 < 0.0 || state.tendon_force2 < 0.0)
        {
            self.negative_tendon_reported = true;
            log.warning(&format!(
                "t = {} s: tendon force went negative (F_t1 = {} gf, F_t2 = {} gf): the tendon is \
                 in compression, a known limit of this model class (model.md §2); continuing \
                 without clamping. Reported once per run.",
                time + step,
                state.tendon_force1,
                state.tendon_force2
            ));
            return Ok(Outcome::Warning);
        }
        Ok(Outcome::Ok)
    }
}

fmi2::export_fmi2!(Plant);
