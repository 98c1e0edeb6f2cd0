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

#[cfg(test)]
mod tests {
    //! The state machine and the FMU state on a toy model (exponential decay ẋ = −k·x + u), so
    //! that this crate is tested without any FMU of the workspace.
    use super::*;
    use crate::schema::{Bound, ContinuousState, DefaultExperiment, ModelInfo, Variable, declare};
    use crate::schema::{LogCategory, Variability};

    #[derive(Clone, Debug, PartialEq)]
    struct Decay {
        x: f64,
        k: f64,
        u: f64,
    }

    #[derive(Debug, thiserror::Error)]
    #[error("decay failed")]
    struct DecayError;

    static VARIABLES: [Variable<Decay>; 4] = [
        declare::output("x", 0, "state").real("T", |m: &Decay| m.x),
        declare::local("der(x)", 1, "derivative").real("T", |m: &Decay| m.u - m.k * m.x),
        declare::parameter("k", 2, Variability::Fixed, "rate").real(
            "T",
            2.0,
            Bound::Positive,
            |m: &Decay| m.k,
            |m, v| m.k = v,
        ),
        declare::input("u", 3, "input").real(
            "T",
            0.0,
            Bound::Finite,
            |m: &Decay| m.u,
            |m, v| m.u = v,
        ),
    ];

    static INFO: ModelInfo<Decay> = ModelInfo {
        model_name: "decay",
        model_identifier: "decay",
        guid: "{decay}",
        description: "toy",
        version: "0",
        license: "none",
        units: &[crate::schema::units::ONE],
        types: &[crate::SimpleType::new("T", "Dimensionless", "1")],
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.1,
        },
        variables: &VARIABLES,
    };

    static STATES: [ContinuousState; 1] = [ContinuousState::new("x", "der(x)", 1.0)];

    impl Model for Decay {
        type Error = DecayError;
        fn info() -> &'static ModelInfo<Self> {
            &INFO
        }
        fn new() -> Self {
            Decay {
                x: 1.0,
                k: 2.0,
                u: 0.0,
            }
        }
        fn update_initial_values(&mut self) {
            self.x = 1.0;
        }
        fn exit_initialization(&mut self, _log: &dyn Log) -> Result<Outcome, DecayError> {
            Ok(Outcome::Ok)
        }
        fn do_step(&mut self, _t: f64, h: f64, _log: &dyn Log) -> Result<Outcome, DecayError> {
            self.x += h * (self.u - self.k * self.x);
            if self.x.abs() > 10.0 {
                return Err(DecayError);
            }
            Ok(Outcome::Ok)
        }
        const CONTINUOUS_STATES: &'static [ContinuousState] = &STATES;
        fn continuous_states(&self, x: &mut [f64]) {
            x[0] = self.x;
        }
        fn set_continuous_states(&mut self, x: &[f64]) {
            self.x = x[0];
        }
        fn derivatives(&self, dx: &mut [f64]) {
            dx[0] = self.u - self.k * self.x;
        }
        const STATE_VERSION: u32 = 1;
        fn save(&self, out: &mut crate::state::StateWriter) {
            let Decay { x, k, u } = self;
            out.f64s(&[*x, *k, *u]);
        }
        fn load(input: &mut crate::state::StateReader<'_>) -> Result<Self, String> {
            let [x, k, u] = input.f64s()?;
            Ok(Decay { x, k, u })
        }
    }

    fn instance(interface: Interface) -> Instance<Decay> {
        Instance::new("toy".into(), interface, Logger::new(None, false))
    }

    fn initialized_cs() -> Instance<Decay> {
        let mut i = instance(Interface::CoSimulation);
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        i
    }

    #[test]
    fn co_simulation_sequence_and_illegal_calls() {
        let mut i = instance(Interface::CoSimulation);
        assert!(matches!(
            i.do_step(0.0, 0.1),
            Err(Fmi2Error::IllegalCall { .. })
        ));
        let mut out = [0.0];
        assert!(i.get_real(&[0], &mut out).is_err(), "GetReal before init");
        i.enter_initialization_mode().unwrap();
        i.get_real(&[0], &mut out).unwrap();
        assert_eq!(out[0], 1.0);
        i.exit_initialization_mode().unwrap();
        assert_eq!(i.phase(), StepComplete);
        assert!(i.exit_initialization_mode().is_err());
        i.do_step(0.0, 0.1).unwrap();
        assert!(i.do_step(0.0, 0.1).is_err(), "not at the FMU's time");
        assert!(i.do_step(0.1, 0.0).is_err() && i.do_step(0.1, -1.0).is_err());
        assert!(i.do_step(0.1, f64::NAN).is_err());
        i.get_real(&[0], &mut out).unwrap();
        assert!((out[0] - 0.8).abs() < 1e-15);
        i.terminate().unwrap();
        assert!(i.do_step(0.2, 0.1).is_err());
        i.reset().unwrap();
        assert_eq!(i.phase(), Instantiated);
        assert_eq!(i.time(), 0.0);
    }

    #[test]
    fn set_real_is_all_or_nothing_and_respects_the_phase() {
        let mut i = initialized_cs();
        // k is fixed: refused after initialization, and the input before it is not applied.
        assert!(matches!(
            i.set_real(&[3, 2], &[5.0, 3.0]),
            Err(Fmi2Error::NotSettable { name: "k", .. })
        ));
        assert_eq!(i.model().u, 0.0);
        assert!(matches!(
            i.set_real(&[3], &[f64::INFINITY]),
            Err(Fmi2Error::ValueRejected { name: "u", .. })
        ));
        assert!(i.set_real(&[99], &[1.0]).is_err());
        assert!(i.set_real(&[0], &[1.0]).is_err(), "an output");
        i.set_real(&[3], &[5.0]).unwrap();
        assert_eq!(i.model().u, 5.0);
        let mut fresh = instance(Interface::CoSimulation);
        assert!(fresh.set_real(&[2], &[0.0]).is_err(), "k must be > 0");
        fresh.set_real(&[2], &[3.0]).unwrap();
        assert_eq!(fresh.model().k, 3.0);
    }

    #[test]
    fn a_failed_step_keeps_the_state_and_time() {
        let mut i = initialized_cs();
        i.set_real(&[3], &[1000.0]).unwrap();
        let before = i.model().clone();
        assert!(matches!(
            i.do_step(0.0, 0.1),
            Err(Fmi2Error::StepDiscarded { .. })
        ));
        assert_eq!(i.model(), &before);
        assert_eq!(
            i.get_real_status(StatusKind::LastSuccessfulTime).unwrap(),
            0.0
        );
        // A smaller step may succeed from the same point.
        i.do_step(0.0, 0.001).unwrap();
    }

    #[test]
    fn model_exchange_sequence() {
        let mut i = instance(Interface::ModelExchange);
        assert!(i.do_step(0.0, 0.1).is_err());
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        assert_eq!(i.phase(), EventMode);
        assert_eq!(i.new_discrete_states().unwrap(), EventInfo::default());
        assert!(
            i.set_continuous_states(&[0.5]).is_err(),
            "not in event mode"
        );
        i.enter_continuous_time_mode().unwrap();
        i.set_time(0.5).unwrap();
        i.set_continuous_states(&[0.5]).unwrap();
        assert!(i.set_continuous_states(&[f64::NAN]).is_err());
        assert!(i.set_continuous_states(&[0.5, 1.0]).is_err());
        assert!(
            i.set_real(&[2], &[1.0]).is_err(),
            "parameters not in CT mode"
        );
        let mut dx = [0.0];
        i.get_derivatives(&mut dx).unwrap();
        assert_eq!(dx[0], -1.0);
        assert!(i.get_event_indicators(0).is_ok() && i.get_event_indicators(1).is_err());
        i.completed_integrator_step().unwrap();
        i.enter_event_mode().unwrap();
        i.terminate().unwrap();
    }

    #[test]
    fn fmu_state_round_trip_and_refusals() {
        let mut a = initialized_cs();
        a.set_real(&[3], &[0.25]).unwrap();
        a.do_step(0.0, 0.1).unwrap();
        let saved = a.get_fmu_state().unwrap();
        let bytes = saved.serialize();
        a.do_step(0.1, 0.1).unwrap();
        let mut b = instance(Interface::CoSimulation);
        let restored = b.deserialize_fmu_state(&bytes).unwrap();
        b.set_fmu_state(&restored).unwrap();
        assert_eq!(b.model(), &saved.model);
        assert_eq!(b.time().to_bits(), 0.1_f64.to_bits());
        assert_eq!(b.phase(), StepComplete);
        for len in 0..bytes.len() {
            assert!(b.deserialize_fmu_state(&bytes[..len]).is_err(), "len {len}");
        }
        for at in 0..bytes.len() {
            let mut corrupt = bytes.clone();
            corrupt[at] ^= 0x10;
            assert!(b.deserialize_fmu_state(&corrupt).is_err(), "byte {at}");
        }
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(b.deserialize_fmu_state(&longer).is_err());
        let me = instance(Interface::ModelExchange);
        assert!(matches!(
            me.deserialize_fmu_state(&bytes),
            Err(Fmi2Error::BadFmuState { .. })
        ));
    }

    #[test]
    fn the_toy_table_is_consistent() {
        // (Without its TypeDefinitions the check reports "x: no type T" for every variable.)
        assert_eq!(crate::table_problems::<Decay>(), Vec::<String>::new());
    }

    #[test]
    fn debug_logging_categories() {
        let mut logger = Logger::new(Some(Box::new(|_, _, _| {})), false);
        assert!(!logger.enabled(LogCategory::Events));
        assert!(logger.enabled(LogCategory::StatusError));
        logger.set_debug_logging(true, &[]).unwrap();
        assert!(logger.enabled(LogCategory::Events));
        logger
            .set_debug_logging(false, &["logStatusError"])
            .unwrap();
        assert!(!logger.enabled(LogCategory::StatusError));
        assert!(logger.enabled(LogCategory::Events));
        assert!(logger.set_debug_logging(true, &["logNothing"]).is_err());
    }
}
