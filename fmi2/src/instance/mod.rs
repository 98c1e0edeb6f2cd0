//! One FMU instance: the FMI 2.0 state machines (co-simulation and Model Exchange) and the safe
//! implementation of every fmi2* function, split by function group as the standard groups them:
//! `common` (life cycle, get/set, directional derivatives), `co_simulation`,
//! `model_exchange` and `fmu_state`. Every function starts with the one check of the
//! function table ([`crate::functions`]). Nothing here is `unsafe`; the C shell in
//! [`crate::ffi`] converts pointers to slices and strings, and status codes back.

mod co_simulation;
mod common;
mod fmu_state;
mod model_exchange;

pub use crate::errors::{CallResult, Fmi2Error};
pub use crate::interface::Interface;
pub use crate::logging::{Logger, Sink};
pub use crate::phase::Phase;
pub use crate::status::{Status, StatusKind};

use crate::functions::Function;
use crate::phase::Phase::{
    ContinuousTimeMode, Error as ErrorPhase, EventMode, InitializationMode, Instantiated,
    StepComplete, Terminated,
};
use crate::state::Snapshot;
use crate::{Log, Model, Outcome};

impl<M: Model> Snapshot<M> {
    /// The state right after fmi2Instantiate (and fmi2Reset).
    fn instantiated(interface: Interface) -> Self {
        Snapshot {
            interface,
            phase: Instantiated,
            time: 0.0,
            stop_time: None,
            model: M::new(),
            last_step_status: Status::Ok,
        }
    }
}

/// fmi2EventInfo as NewDiscreteStates reports it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EventInfo {
    /// newDiscreteStatesNeeded.
    pub new_discrete_states_needed: bool,
    /// terminateSimulation.
    pub terminate_simulation: bool,
    /// nominalsOfContinuousStatesChanged.
    pub nominals_changed: bool,
    /// valuesOfContinuousStatesChanged.
    pub values_changed: bool,
    /// nextEventTime, if defined.
    pub next_event_time: Option<f64>,
}

/// Absolute tolerance on time comparisons (communication point against the FMU's time, stop
/// time), s: absorbs the round-off of hosts that count time differently (10 × 0.1 s against
/// 1.0 s) and, unlike a relative tolerance, cannot hide a real mismatch at large times.
pub const TIME_TOLERANCE: f64 = 1e-9;

fn times_match(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= TIME_TOLERANCE
}

/// One FMU instance.
pub struct Instance<M: Model> {
    name: String,
    logger: Logger,
    /// The whole simulation state in one plain struct: FMU states and rollback are copies of it.
    core: Snapshot<M>,
}

impl<M: Model> Instance<M> {
    /// A new instance named `name` for `interface`, in state instantiated with start values.
    pub fn new(name: String, interface: Interface, logger: Logger) -> Self {
        let instance = Instance {
            name,
            logger,
            core: Snapshot::instantiated(interface),
        };
        instance.logger.event(&format!(
            "instantiated \"{}\" ({} {})",
            instance.name,
            M::info().model_identifier,
            M::info().guid
        ));
        instance
    }

    /// The instance name given to fmi2Instantiate.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The logger (for the C shell's own messages).
    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    /// The current state of the state machine.
    pub fn phase(&self) -> Phase {
        self.core.phase
    }

    /// The FMU's current time, s.
    pub fn time(&self) -> f64 {
        self.core.time
    }

    /// The model (read-only, for tests and benchmarks).
    pub fn model(&self) -> &M {
        &self.core.model
    }

    /// The interface the instance was created for.
    pub fn interface(&self) -> Interface {
        self.core.interface
    }

    /// Refuses a call of `function` that FMI 2.0 does not allow in this instance's interface and
    /// phase (the one check of [`Function::check`]).
    fn check(&self, function: &Function) -> CallResult<()> {
        function.check(self.core.interface, self.core.phase)
    }

    /// Puts the instance into the error state after an internal failure.
    pub fn enter_error_state(&mut self) {
        self.core.phase = ErrorPhase;
    }
}

fn outcome_status(outcome: Outcome) -> Status {
    match outcome {
        Outcome::Ok => Status::Ok,
        Outcome::Warning => Status::Warning,
    }
}
