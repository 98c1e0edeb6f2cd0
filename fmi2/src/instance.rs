//! One FMU instance: the FMI 2.0 state machines (co-simulation and Model Exchange) and the safe
//! implementation of every fmi2* function. Nothing here is `unsafe`; the C shell in
//! [`crate::ffi`] converts pointers to slices and strings, and status codes back.

use crate::schema::{Causality, LogCategory, ScalarType, Value, Variability, Variable};
use crate::state::{Snapshot, StateError};
use crate::{Log, Model, Outcome};

/// The FMI interface an instance was created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// fmi2ModelExchange: the environment integrates the continuous states.
    ModelExchange,
    /// fmi2CoSimulation: the FMU integrates over fmi2DoStep.
    CoSimulation,
}

impl Interface {
    /// The code in a serialized FMU state (fmi2Type's values).
    pub fn code(self) -> u8 {
        match self {
            Interface::ModelExchange => 0,
            Interface::CoSimulation => 1,
        }
    }

    /// The interface of a code.
    pub fn from_code(code: u8) -> Option<Interface> {
        [Interface::ModelExchange, Interface::CoSimulation]
            .into_iter()
            .find(|i| i.code() == code)
    }
}

/// Status of a call, as fmi2Status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK.
    Ok,
    /// fmi2Warning.
    Warning,
    /// fmi2Discard.
    Discard,
    /// fmi2Error.
    Error,
    /// fmi2Fatal.
    Fatal,
}

impl Status {
    /// Every status, in fmi2Status order.
    pub const ALL: [Status; 5] = [
        Status::Ok,
        Status::Warning,
        Status::Discard,
        Status::Error,
        Status::Fatal,
    ];
}

/// The states of the FMI 2.0 state machines (co-simulation §4.2.4, Model Exchange §3.2.3) that
/// this crate uses.
///
/// fmi2DoStep never returns fmi2Pending (steps are synchronous), so stepInProgress and
/// stepCanceled are never entered; a discarded step restores the state before it, so the
/// instance stays in `StepComplete` at the same communication point (see the README).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Co-simulation: initialized; at a communication point.
    StepComplete,
    /// Model Exchange: event mode (after initialization, fmi2EnterEventMode).
    EventMode,
    /// Model Exchange: continuous-time mode (the environment integrates).
    ContinuousTimeMode,
    /// After fmi2Terminate.
    Terminated,
    /// After an internal error (a caught panic): only reads, fmi2Reset and fmi2FreeInstance.
    Error,
}

impl Phase {
    /// Every phase.
    pub const ALL: [Phase; 7] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::EventMode,
        Phase::ContinuousTimeMode,
        Phase::Terminated,
        Phase::Error,
    ];
}

impl Phase {
    /// The code of the phase in a serialized FMU state: explicit, so that reordering or adding
    /// phases cannot change the meaning of stored states (0 is no phase).
    pub fn code(self) -> u8 {
        match self {
            Phase::Instantiated => 1,
            Phase::InitializationMode => 2,
            Phase::StepComplete => 3,
            Phase::EventMode => 4,
            Phase::ContinuousTimeMode => 5,
            Phase::Terminated => 6,
            Phase::Error => 7,
        }
    }

    /// The phase of a code.
    pub fn from_code(code: u8) -> Option<Phase> {
        Phase::ALL.into_iter().find(|p| p.code() == code)
    }

    fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "instantiated",
            Phase::InitializationMode => "initializationMode",
            Phase::StepComplete => "stepComplete",
            Phase::EventMode => "eventMode",
            Phase::ContinuousTimeMode => "continuousTimeMode",
            Phase::Terminated => "terminated",
            Phase::Error => "error",
        }
    }
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

use Phase::{
    ContinuousTimeMode, Error as ErrorPhase, EventMode, InitializationMode, Instantiated,
    StepComplete, Terminated,
};

/// Phases in which each function may be called (the call-sequence tables of FMI 2.0 §3.2.3 and
/// §4.2.4). Functions of only one interface are also checked against the instance's interface.
mod allowed {
    use super::*;
    pub const ALL: &[Phase] = &Phase::ALL;
    pub const SETUP_EXPERIMENT: &[Phase] = &[Instantiated];
    pub const ENTER_INITIALIZATION: &[Phase] = &[Instantiated];
    pub const EXIT_INITIALIZATION: &[Phase] = &[InitializationMode];
    pub const TERMINATE: &[Phase] = &[StepComplete, EventMode, ContinuousTimeMode];
    pub const GET: &[Phase] = &[
        InitializationMode,
        StepComplete,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        ErrorPhase,
    ];
    pub const SET: &[Phase] = &[
        Instantiated,
        InitializationMode,
        StepComplete,
        EventMode,
        ContinuousTimeMode,
    ];
    /// fmi2SetInteger, fmi2SetBoolean, fmi2SetString: not in continuous-time mode, where only
    /// fmi2SetReal is allowed (FMI 2.0 §3.2.3).
    pub const SET_DISCRETE: &[Phase] = &[Instantiated, InitializationMode, StepComplete, EventMode];
    pub const DO_STEP: &[Phase] = &[StepComplete];
    pub const STATUS: &[Phase] = &[StepComplete, Terminated];
    pub const OUTPUT_DERIVATIVES: &[Phase] = &[StepComplete, Terminated, ErrorPhase];
    /// fmi2CancelStep is only legal while an asynchronous step is pending, which never happens.
    pub const CANCEL_STEP: &[Phase] = &[];
    /// Get/Set/Free/Serialize FMU state: every state but those without a model.
    pub const FMU_STATE: &[Phase] = &Phase::ALL;
    pub const DIRECTIONAL_DERIVATIVE: &[Phase] = GET;
    pub const SET_TIME: &[Phase] = &[EventMode, ContinuousTimeMode];
    pub const SET_CONTINUOUS_STATES: &[Phase] = &[ContinuousTimeMode];
    pub const GET_DERIVATIVES: &[Phase] = &[
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        ErrorPhase,
    ];
    pub const GET_NOMINALS: &[Phase] = &[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        ErrorPhase,
    ];
    pub const ENTER_EVENT_MODE: &[Phase] = &[EventMode, ContinuousTimeMode];
    pub const NEW_DISCRETE_STATES: &[Phase] = &[EventMode];
    pub const ENTER_CONTINUOUS_TIME_MODE: &[Phase] = &[EventMode];
    pub const COMPLETED_INTEGRATOR_STEP: &[Phase] = &[ContinuousTimeMode];
}

/// Everything that can go wrong in a call, with what the host needs to know to fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Fmi2Error {
    /// A function called in a state where FMI 2.0 forbids it.
    #[error("{function} may not be called in state {phase}")]
    IllegalCall {
        /// The fmi2 function.
        function: &'static str,
        /// The instance's state.
        phase: Phase,
    },
    /// A value reference that the FMU does not have (for this type).
    #[error("{function}: unknown value reference {value_reference} (see modelDescription.xml)")]
    UnknownValueReference {
        /// The fmi2 function.
        function: &'static str,
        /// The offending value reference.
        value_reference: u32,
    },
    /// A value reference of a variable of another type than the function's.
    #[error(
        "{function}: value reference {value_reference} is {name}, a {scalar_type} variable \
         (see modelDescription.xml); nothing was changed"
    )]
    WrongType {
        /// The fmi2 function.
        function: &'static str,
        /// Variable name.
        name: &'static str,
        /// The offending value reference.
        value_reference: u32,
        /// The variable's type.
        scalar_type: &'static str,
    },
    /// A variable that may not be set now (or never).
    #[error("variable {name} ({causality}, {variability}) may not be set in state {phase}")]
    NotSettable {
        /// Variable name.
        name: &'static str,
        /// Its causality.
        causality: &'static str,
        /// Its variability.
        variability: &'static str,
        /// The instance's state.
        phase: Phase,
    },
    /// A value outside a variable's admissible range (NaN and infinities included).
    #[error("{name} = {value} rejected: it must be {rule}; nothing was changed")]
    ValueRejected {
        /// Variable name.
        name: &'static str,
        /// The value given.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
    /// A required pointer argument was NULL.
    #[error("{function}: argument {argument} is NULL")]
    NullPointer {
        /// The fmi2 function.
        function: &'static str,
        /// The argument name.
        argument: &'static str,
    },
    /// Any other bad argument.
    #[error("{function}: {reason}")]
    InvalidArgument {
        /// The fmi2 function.
        function: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A function of the other interface (e.g. fmi2DoStep on a Model Exchange instance).
    #[error(
        "{function} does not belong to the {interface:?} interface this instance was created for"
    )]
    WrongInterface {
        /// The fmi2 function.
        function: &'static str,
        /// The instance's interface.
        interface: Interface,
    },
    /// An FMU state that cannot be used.
    #[error("{function}: FMU state refused, nothing changed: {reason}")]
    BadFmuState {
        /// The fmi2 function.
        function: &'static str,
        /// Why.
        reason: String,
    },
    /// A function whose capability flag is false in modelDescription.xml.
    #[error("{function} is not supported by this FMU ({reason})")]
    Unsupported {
        /// The fmi2 function.
        function: &'static str,
        /// Which capability is off.
        reason: &'static str,
    },
    /// The model refused to initialize.
    #[error("initialization failed: {0}")]
    Initialization(String),
    /// The model could not compute a step; the state before it is kept.
    #[error("step from t = {time} s by {step} s discarded, state at t = {time} s kept: {reason}")]
    StepDiscarded {
        /// Communication point.
        time: f64,
        /// Step size.
        step: f64,
        /// The model's reason.
        reason: String,
    },
    /// A panic inside the FMU, caught at the C boundary.
    #[error(
        "internal error in {function} (a bug in the FMU, please report it): {message}; \
         the instance is now in the error state (fmi2Reset or fmi2FreeInstance)"
    )]
    Internal {
        /// The fmi2 function.
        function: &'static str,
        /// The panic message.
        message: String,
    },
}

impl Fmi2Error {
    /// The status that the C function returns for this error.
    pub fn status(&self) -> Status {
        match self {
            Fmi2Error::StepDiscarded { .. } => Status::Discard,
            _ => Status::Error,
        }
    }

    /// The log category the error is reported under.
    pub fn category(&self) -> LogCategory {
        match self {
            Fmi2Error::StepDiscarded { .. } => LogCategory::StatusDiscard,
            _ => LogCategory::StatusError,
        }
    }
}

/// Result of a safe fmi2 function.
pub type CallResult<T = Status> = Result<T, Fmi2Error>;

/// The host's message sink: a closure around the logger callback, set up by the C shell.
pub type Sink = Box<dyn Fn(Status, LogCategory, &str)>;

/// Message delivery, filtered by the categories the host enabled.
pub struct Logger {
    sink: Option<Sink>,
    enabled: [bool; LogCategory::ALL.len()],
}

impl Logger {
    /// A logger delivering to `sink` (none: silent), debug categories on if `debug_logging`.
    pub fn new(sink: Option<Sink>, debug_logging: bool) -> Self {
        let mut logger = Logger {
            sink,
            enabled: [false; LogCategory::ALL.len()],
        };
        for category in LogCategory::ALL {
            logger.enabled[category as usize] = category.on_by_default() || debug_logging;
        }
        logger
    }

    /// Whether messages of `category` are delivered.
    pub fn enabled(&self, category: LogCategory) -> bool {
        self.sink.is_some() && self.enabled[category as usize]
    }

    /// Delivers `message` if its category is on.
    pub fn log(&self, status: Status, category: LogCategory, message: &str) {
        if let Some(sink) = &self.sink
            && self.enabled[category as usize]
        {
            sink(status, category, message);
        }
    }

    /// fmi2SetDebugLogging: with no names, every debug category (logEvents, logCalls) follows
    /// `on`; with names, exactly the named categories do (status categories included).
    pub fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> CallResult {
        if names.is_empty() {
            for category in LogCategory::ALL {
                if !category.on_by_default() {
                    self.enabled[category as usize] = on;
                }
            }
            return Ok(Status::Ok);
        }
        let mut categories = Vec::with_capacity(names.len());
        for name in names {
            let category =
                LogCategory::from_name(name).ok_or_else(|| Fmi2Error::InvalidArgument {
                    function: "fmi2SetDebugLogging",
                    reason: format!(
                        "unknown log category \"{name}\" (declared: {})",
                        LogCategory::ALL.map(LogCategory::name).join(", ")
                    ),
                })?;
            categories.push(category);
        }
        for category in categories {
            self.enabled[category as usize] = on;
        }
        Ok(Status::Ok)
    }
}

impl Log for Logger {
    fn warning(&self, message: &str) {
        self.log(Status::Warning, LogCategory::StatusWarning, message);
    }

    fn event(&self, message: &str) {
        self.log(Status::Ok, LogCategory::Events, message);
    }
}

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

/// Status kinds of fmi2Get*Status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusKind {
    /// fmi2DoStepStatus.
    DoStepStatus,
    /// fmi2PendingStatus.
    PendingStatus,
    /// fmi2LastSuccessfulTime.
    LastSuccessfulTime,
    /// fmi2Terminated.
    Terminated,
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

    fn require_interface(&self, function: &'static str, interface: Interface) -> CallResult<()> {
        if self.core.interface == interface {
            Ok(())
        } else {
            Err(Fmi2Error::WrongInterface {
                function,
                interface: self.core.interface,
            })
        }
    }

    fn require(&self, function: &'static str, phases: &[Phase]) -> CallResult<()> {
        if phases.contains(&self.core.phase) {
            Ok(())
        } else {
            Err(Fmi2Error::IllegalCall {
                function,
                phase: self.core.phase,
            })
        }
    }

    /// Puts the instance into the error state after an internal failure.
    pub fn enter_error_state(&mut self) {
        self.core.phase = ErrorPhase;
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        self.require("fmi2SetDebugLogging", allowed::ALL)?;
        self.logger.set_debug_logging(on, categories)
    }

    /// fmi2SetupExperiment. A defined tolerance goes to the model ([`Model::set_tolerance`]).
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> CallResult {
        const F: &str = "fmi2SetupExperiment";
        self.require(F, allowed::SETUP_EXPERIMENT)?;
        if let Some(tolerance) = tolerance
            && !(tolerance.is_finite() && tolerance > 0.0)
        {
            return Err(Fmi2Error::InvalidArgument {
                function: F,
                reason: format!("tolerance = {tolerance} must be finite and positive"),
            });
        }
        if !start_time.is_finite() {
            return Err(Fmi2Error::InvalidArgument {
                function: F,
                reason: format!("startTime = {start_time} is not finite"),
            });
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return Err(Fmi2Error::InvalidArgument {
                function: F,
                reason: format!("stopTime = {stop} must be finite and >= startTime = {start_time}"),
            });
        }
        self.core.time = start_time;
        self.core.stop_time = stop_time;
        self.core.model.set_tolerance(tolerance);
        Ok(Status::Ok)
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.require("fmi2EnterInitializationMode", allowed::ENTER_INITIALIZATION)?;
        self.core.model.update_initial_values();
        self.core.phase = InitializationMode;
        self.logger.event("entered initialization mode");
        Ok(Status::Ok)
    }

    /// fmi2ExitInitializationMode: the model fixes its initial state; on refusal the instance
    /// stays in initialization mode so that the host can correct the parameters.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.require("fmi2ExitInitializationMode", allowed::EXIT_INITIALIZATION)?;
        let mut model = self.core.model.clone();
        let outcome = model
            .exit_initialization(&self.logger)
            .map_err(|e| Fmi2Error::Initialization(e.to_string()))?;
        self.core.model = model;
        self.core.phase = match self.core.interface {
            Interface::CoSimulation => StepComplete,
            Interface::ModelExchange => EventMode,
        };
        self.logger.event(&format!(
            "initialized at t = {} s; now in {}",
            self.core.time, self.core.phase
        ));
        Ok(outcome_status(outcome))
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> CallResult {
        self.require("fmi2Terminate", allowed::TERMINATE)?;
        self.core.phase = Terminated;
        self.logger
            .event(&format!("terminated at t = {} s", self.core.time));
        Ok(Status::Ok)
    }

    /// fmi2Reset: back to the state after fmi2Instantiate, every variable at its start value.
    pub fn reset(&mut self) -> CallResult {
        self.require("fmi2Reset", allowed::ALL)?;
        self.core = Snapshot::instantiated(self.core.interface);
        self.logger.event("reset to the instantiated state");
        Ok(Status::Ok)
    }

    /// The variable of `vr` if it is of one of the `types` that `function` accesses.
    fn variable_for(
        function: &'static str,
        vr: u32,
        types: &[ScalarType],
    ) -> CallResult<&'static Variable<M>> {
        let variable = M::info()
            .variable(vr)
            .ok_or(Fmi2Error::UnknownValueReference {
                function,
                value_reference: vr,
            })?;
        if types.contains(&variable.scalar_type) {
            Ok(variable)
        } else {
            Err(Fmi2Error::WrongType {
                function,
                name: variable.name,
                value_reference: vr,
                scalar_type: variable.scalar_type.as_str(),
            })
        }
    }

    /// fmi2Get*: reads every variable of `vrs` (of the `types` of `function`) into `out`.
    fn get_values<T>(
        &self,
        function: &'static str,
        types: &[ScalarType],
        vrs: &[u32],
        out: &mut [T],
        convert: fn(Value) -> Option<T>,
    ) -> CallResult {
        self.require(function, allowed::GET)?;
        let time = self.core.time;
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let variable = Self::variable_for(function, *vr, types)?;
            *slot = convert(variable.read(&self.core.model, time)).ok_or_else(|| {
                Fmi2Error::WrongType {
                    function,
                    name: variable.name,
                    value_reference: *vr,
                    scalar_type: variable.scalar_type.as_str(),
                }
            })?;
        }
        Ok(Status::Ok)
    }

    /// fmi2GetReal.
    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        self.get_values(
            "fmi2GetReal",
            &[ScalarType::Real],
            vrs,
            values,
            |v| match v {
                Value::Real(x) => Some(x),
                _ => None,
            },
        )
    }

    /// fmi2GetInteger (Integer and Enumeration variables).
    pub fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> CallResult {
        self.get_values(
            "fmi2GetInteger",
            &[ScalarType::Integer, ScalarType::Enumeration],
            vrs,
            values,
            |v| match v {
                Value::Integer(x) => Some(x),
                _ => None,
            },
        )
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&self, vrs: &[u32], values: &mut [bool]) -> CallResult {
        self.get_values(
            "fmi2GetBoolean",
            &[ScalarType::Boolean],
            vrs,
            values,
            |v| match v {
                Value::Boolean(x) => Some(x),
                _ => None,
            },
        )
    }

    /// fmi2GetString: the FMUs of this workspace have no String variables, so any value
    /// reference is refused (an empty request is fine where the function is legal).
    pub fn get_string(&self, vrs: &[u32]) -> CallResult {
        self.get_values::<()>("fmi2GetString", &[], vrs, &mut vec![(); vrs.len()], |_| {
            None
        })
    }

    /// fmi2Set*: all-or-nothing, every value is checked (type, phase, rule) before any is
    /// applied.
    fn set_values(
        &mut self,
        function: &'static str,
        phases: &[Phase],
        types: &[ScalarType],
        vrs: &[u32],
        values: impl Iterator<Item = Value>,
    ) -> CallResult {
        self.require(function, phases)?;
        let phase = self.core.phase;
        let mut checked = Vec::with_capacity(vrs.len());
        for (vr, value) in vrs.iter().zip(values) {
            let variable = Self::variable_for(function, *vr, types)?;
            let input = variable.causality == Causality::Input;
            let tunable = variable.causality == Causality::Parameter
                && variable.variability == Variability::Tunable;
            let settable_now = match phase {
                Instantiated | InitializationMode => variable.start.is_some(),
                // Model Exchange, continuous-time mode: continuous inputs only (FMI 2.0 §3.2.3).
                ContinuousTimeMode => input && variable.variability == Variability::Continuous,
                _ => input || tunable,
            };
            if !(variable.settable() && settable_now) {
                return Err(Fmi2Error::NotSettable {
                    name: variable.name,
                    causality: variable.causality.as_str(),
                    variability: variable.variability.as_str(),
                    phase,
                });
            }
            if !variable.admits(value) {
                return Err(Fmi2Error::ValueRejected {
                    name: variable.name,
                    value: value.to_string(),
                    rule: variable.rule(),
                });
            }
            checked.push((variable, value));
        }
        for (variable, value) in checked {
            variable.write(&mut self.core.model, value);
            if variable.causality == Causality::Parameter {
                self.logger
                    .event(&format!("parameter {} = {value}", variable.name));
            }
        }
        if matches!(phase, Instantiated | InitializationMode) {
            self.core.model.update_initial_values();
        }
        Ok(Status::Ok)
    }

    /// fmi2SetReal. All-or-nothing: every value is checked before any is applied.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        self.set_values(
            "fmi2SetReal",
            allowed::SET,
            &[ScalarType::Real],
            vrs,
            values.iter().map(|v| Value::Real(*v)),
        )
    }

    /// fmi2SetInteger (Integer and Enumeration variables), all-or-nothing.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        self.set_values(
            "fmi2SetInteger",
            allowed::SET_DISCRETE,
            &[ScalarType::Integer, ScalarType::Enumeration],
            vrs,
            values.iter().map(|v| Value::Integer(*v)),
        )
    }

    /// fmi2SetBoolean, all-or-nothing.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        self.set_values(
            "fmi2SetBoolean",
            allowed::SET_DISCRETE,
            &[ScalarType::Boolean],
            vrs,
            values.iter().map(|v| Value::Boolean(*v)),
        )
    }

    /// fmi2SetString: no String variables, so any value reference is refused.
    pub fn set_string(&mut self, vrs: &[u32]) -> CallResult {
        self.set_values(
            "fmi2SetString",
            allowed::SET_DISCRETE,
            &[],
            vrs,
            std::iter::repeat(Value::Boolean(false)),
        )
    }

    /// fmi2DoStep: integrates one communication step on a copy of the model and keeps it only if
    /// the model succeeds.
    pub fn do_step(&mut self, current_time: f64, step: f64) -> CallResult {
        const F: &str = "fmi2DoStep";
        self.require_interface(F, Interface::CoSimulation)?;
        self.require(F, allowed::DO_STEP)?;
        let invalid = |reason: String| Fmi2Error::InvalidArgument {
            function: F,
            reason,
        };
        if !(step.is_finite() && step > 0.0) {
            return Err(invalid(format!(
                "communicationStepSize = {step} must be finite and > 0"
            )));
        }
        if !current_time.is_finite() || !times_match(current_time, self.core.time) {
            return Err(invalid(format!(
                "currentCommunicationPoint = {current_time} s is not the FMU's time {} s \
                 (steps must be contiguous; tolerance {TIME_TOLERANCE} s)",
                self.core.time
            )));
        }
        let end = current_time + step;
        if let Some(stop) = self.core.stop_time
            && end > stop
            && !times_match(end, stop)
        {
            return Err(invalid(format!(
                "the step would end at {end} s, beyond the stopTime {stop} s of fmi2SetupExperiment"
            )));
        }
        let mut model = self.core.model.clone();
        match model.do_step(current_time, step, &self.logger) {
            Ok(outcome) => {
                self.core.model = model;
                self.core.time = end;
                self.core.last_step_status = outcome_status(outcome);
                Ok(self.core.last_step_status)
            }
            Err(e) => {
                self.core.last_step_status = Status::Discard;
                Err(Fmi2Error::StepDiscarded {
                    time: current_time,
                    step,
                    reason: e.to_string(),
                })
            }
        }
    }

    /// fmi2CancelStep: legal only while a step is pending, which never happens here.
    pub fn cancel_step(&self) -> CallResult {
        self.require_interface("fmi2CancelStep", Interface::CoSimulation)?;
        self.require("fmi2CancelStep", allowed::CANCEL_STEP)?;
        Ok(Status::Ok)
    }

    fn require_status(&self, function: &'static str) -> CallResult<()> {
        self.require_interface(function, Interface::CoSimulation)?;
        self.require(function, allowed::STATUS)
    }

    fn no_such_status(function: &'static str, kind: StatusKind) -> Fmi2Error {
        Fmi2Error::InvalidArgument {
            function,
            reason: format!(
                "{kind:?} is not available: it is defined only after fmi2DoStep returned \
                 fmi2Pending, and this FMU's steps are synchronous"
            ),
        }
    }

    /// fmi2GetStatus: no status kind applies (no asynchronous steps).
    pub fn get_status(&self, kind: StatusKind) -> CallResult<Status> {
        const F: &str = "fmi2GetStatus";
        self.require_status(F)?;
        Err(Self::no_such_status(F, kind))
    }

    /// fmi2GetRealStatus: fmi2LastSuccessfulTime is the FMU's time (a discarded step leaves it at
    /// the communication point where the step started).
    pub fn get_real_status(&self, kind: StatusKind) -> CallResult<f64> {
        const F: &str = "fmi2GetRealStatus";
        self.require_status(F)?;
        match kind {
            StatusKind::LastSuccessfulTime => Ok(self.core.time),
            _ => Err(Self::no_such_status(F, kind)),
        }
    }

    /// fmi2GetIntegerStatus: no integer status kinds exist in FMI 2.0.
    pub fn get_integer_status(&self, kind: StatusKind) -> CallResult<i32> {
        const F: &str = "fmi2GetIntegerStatus";
        self.require_status(F)?;
        Err(Self::no_such_status(F, kind))
    }

    /// fmi2GetBooleanStatus: fmi2Terminated is false (the FMU never asks to stop).
    pub fn get_boolean_status(&self, kind: StatusKind) -> CallResult<bool> {
        const F: &str = "fmi2GetBooleanStatus";
        self.require_status(F)?;
        match kind {
            StatusKind::Terminated => Ok(false),
            _ => Err(Self::no_such_status(F, kind)),
        }
    }

    /// fmi2GetStringStatus: fmi2PendingStatus only exists while a step is pending.
    pub fn get_string_status(&self, kind: StatusKind) -> CallResult<()> {
        const F: &str = "fmi2GetStringStatus";
        self.require_status(F)?;
        Err(Self::no_such_status(F, kind))
    }

    /// fmi2SetRealInputDerivatives: canInterpolateInputs is false.
    pub fn set_real_input_derivatives(&self) -> CallResult {
        const F: &str = "fmi2SetRealInputDerivatives";
        self.require_interface(F, Interface::CoSimulation)?;
        self.require(F, allowed::SET)?;
        Err(Fmi2Error::Unsupported {
            function: F,
            reason: "canInterpolateInputs=\"false\": inputs are held constant over each step",
        })
    }

    /// fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0.
    pub fn get_real_output_derivatives(&self) -> CallResult {
        const F: &str = "fmi2GetRealOutputDerivatives";
        self.require_interface(F, Interface::CoSimulation)?;
        self.require(F, allowed::OUTPUT_DERIVATIVES)?;
        Err(Fmi2Error::Unsupported {
            function: F,
            reason: "maxOutputDerivativeOrder=\"0\"",
        })
    }

    // ----- FMU state -------------------------------------------------------------------------

    /// fmi2GetFMUstate: a copy of the whole instance state.
    pub fn get_fmu_state(&self) -> CallResult<Snapshot<M>> {
        self.require("fmi2GetFMUstate", allowed::FMU_STATE)?;
        Ok(self.core.clone())
    }

    fn check_snapshot(&self, function: &'static str, snapshot: &Snapshot<M>) -> CallResult<()> {
        if snapshot.interface != self.core.interface {
            return Err(Fmi2Error::BadFmuState {
                function,
                reason: format!(
                    "it was taken from a {:?} instance, this one is {:?}",
                    snapshot.interface, self.core.interface
                ),
            });
        }
        Ok(())
    }

    /// fmi2SetFMUstate: restores a copy taken by [`Instance::get_fmu_state`] (from this or
    /// another instance of the same FMU and interface).
    pub fn set_fmu_state(&mut self, snapshot: &Snapshot<M>) -> CallResult {
        const F: &str = "fmi2SetFMUstate";
        self.require(F, allowed::FMU_STATE)?;
        self.check_snapshot(F, snapshot)?;
        self.core = snapshot.clone();
        self.logger.event(&format!(
            "FMU state restored: t = {} s, {}",
            self.core.time, self.core.phase
        ));
        Ok(Status::Ok)
    }

    /// fmi2FreeFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate: legal in every state.
    pub fn require_fmu_state_call(&self, function: &'static str) -> CallResult<()> {
        self.require(function, allowed::FMU_STATE)
    }

    /// fmi2DeSerializeFMUstate: reads a serialized state and checks it against this instance.
    pub fn deserialize_fmu_state(&self, bytes: &[u8]) -> CallResult<Snapshot<M>> {
        const F: &str = "fmi2DeSerializeFMUstate";
        self.require(F, allowed::FMU_STATE)?;
        let snapshot =
            Snapshot::<M>::deserialize(bytes).map_err(|e: StateError| Fmi2Error::BadFmuState {
                function: F,
                reason: e.to_string(),
            })?;
        self.check_snapshot(F, &snapshot)?;
        Ok(snapshot)
    }

    // ----- directional derivatives -------------------------------------------------------------

    /// fmi2GetDirectionalDerivative: `out = (∂unknowns/∂knowns)·seed`, from the model's analytic
    /// Jacobian. Unknowns must be outputs or state derivatives, knowns states or inputs.
    pub fn get_directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> CallResult {
        const F: &str = "fmi2GetDirectionalDerivative";
        self.require(F, allowed::DIRECTIONAL_DERIVATIVE)?;
        if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
            return Err(Fmi2Error::Unsupported {
                function: F,
                reason: "providesDirectionalDerivative=\"false\"",
            });
        }
        let info = M::info();
        let is_state = |vr: u32| M::CONTINUOUS_STATES.iter().any(|s| s.state == vr);
        let is_derivative = |vr: u32| M::CONTINUOUS_STATES.iter().any(|s| s.derivative == vr);
        for vr in unknowns {
            let variable = info.variable(*vr).ok_or(Fmi2Error::UnknownValueReference {
                function: F,
                value_reference: *vr,
            })?;
            if variable.causality != Causality::Output && !is_derivative(*vr) {
                return Err(Fmi2Error::InvalidArgument {
                    function: F,
                    reason: format!(
                        "unknown {} is neither an output nor a state derivative",
                        variable.name
                    ),
                });
            }
        }
        for vr in knowns {
            let variable = info.variable(*vr).ok_or(Fmi2Error::UnknownValueReference {
                function: F,
                value_reference: *vr,
            })?;
            if variable.causality != Causality::Input && !is_state(*vr) {
                return Err(Fmi2Error::InvalidArgument {
                    function: F,
                    reason: format!("known {} is neither an input nor a state", variable.name),
                });
            }
        }
        if let Some(bad) = seed.iter().find(|v| !v.is_finite()) {
            return Err(Fmi2Error::InvalidArgument {
                function: F,
                reason: format!("seed value {bad} is not finite"),
            });
        }
        self.core
            .model
            .directional_derivative(unknowns, knowns, seed, out)
            .map_err(|reason| Fmi2Error::InvalidArgument {
                function: F,
                reason,
            })?;
        Ok(Status::Ok)
    }

    // ----- Model Exchange ----------------------------------------------------------------------

    fn require_me(&self, function: &'static str, phases: &[Phase]) -> CallResult<()> {
        self.require_interface(function, Interface::ModelExchange)?;
        self.require(function, phases)
    }

    fn check_state_count(&self, function: &'static str, n: usize) -> CallResult<()> {
        let expected = M::CONTINUOUS_STATES.len();
        if n == expected {
            Ok(())
        } else {
            Err(Fmi2Error::InvalidArgument {
                function,
                reason: format!("nx = {n}, but the FMU has {expected} continuous states"),
            })
        }
    }

    /// fmi2SetTime.
    pub fn set_time(&mut self, time: f64) -> CallResult {
        const F: &str = "fmi2SetTime";
        self.require_me(F, allowed::SET_TIME)?;
        if !time.is_finite() {
            return Err(Fmi2Error::InvalidArgument {
                function: F,
                reason: format!("time = {time} is not finite"),
            });
        }
        self.core.time = time;
        Ok(Status::Ok)
    }

    /// fmi2SetContinuousStates: all-or-nothing, every value must be finite.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> CallResult {
        const F: &str = "fmi2SetContinuousStates";
        self.require_me(F, allowed::SET_CONTINUOUS_STATES)?;
        self.check_state_count(F, x.len())?;
        if let Some((i, value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            let name = M::info()
                .variable(M::CONTINUOUS_STATES[i].state)
                .map_or("?", |v| v.name);
            return Err(Fmi2Error::ValueRejected {
                name,
                value: value.to_string(),
                rule: "a finite number (the integrator diverged?)".to_owned(),
            });
        }
        self.core.model.set_continuous_states(x);
        Ok(Status::Ok)
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&self, x: &mut [f64]) -> CallResult {
        const F: &str = "fmi2GetContinuousStates";
        self.require_me(F, allowed::GET_DERIVATIVES)?;
        self.check_state_count(F, x.len())?;
        self.core.model.continuous_states(x);
        Ok(Status::Ok)
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&self, dx: &mut [f64]) -> CallResult {
        const F: &str = "fmi2GetDerivatives";
        self.require_me(F, allowed::GET_DERIVATIVES)?;
        self.check_state_count(F, dx.len())?;
        self.core.model.derivatives(dx);
        Ok(Status::Ok)
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&self, nominals: &mut [f64]) -> CallResult {
        const F: &str = "fmi2GetNominalsOfContinuousStates";
        self.require_me(F, allowed::GET_NOMINALS)?;
        self.check_state_count(F, nominals.len())?;
        for (out, state) in nominals.iter_mut().zip(M::CONTINUOUS_STATES) {
            *out = state.nominal;
        }
        Ok(Status::Ok)
    }

    /// fmi2GetEventIndicators: the model has none (it is continuous; its kinks need no events).
    pub fn get_event_indicators(&self, n: usize) -> CallResult {
        const F: &str = "fmi2GetEventIndicators";
        self.require_me(F, allowed::GET_DERIVATIVES)?;
        if n != 0 {
            return Err(Fmi2Error::InvalidArgument {
                function: F,
                reason: format!("ni = {n}, but numberOfEventIndicators is 0"),
            });
        }
        Ok(Status::Ok)
    }

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> CallResult {
        self.require_me("fmi2EnterEventMode", allowed::ENTER_EVENT_MODE)?;
        self.core.phase = EventMode;
        Ok(Status::Ok)
    }

    /// fmi2NewDiscreteStates: no discrete states, no time events.
    pub fn new_discrete_states(&mut self) -> CallResult<EventInfo> {
        self.require_me("fmi2NewDiscreteStates", allowed::NEW_DISCRETE_STATES)?;
        Ok(EventInfo::default())
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> CallResult {
        self.require_me(
            "fmi2EnterContinuousTimeMode",
            allowed::ENTER_CONTINUOUS_TIME_MODE,
        )?;
        self.core.phase = ContinuousTimeMode;
        Ok(Status::Ok)
    }

    /// fmi2CompletedIntegratorStep: never asks for event mode or termination.
    pub fn completed_integrator_step(&mut self) -> CallResult {
        self.require_me(
            "fmi2CompletedIntegratorStep",
            allowed::COMPLETED_INTEGRATOR_STEP,
        )?;
        let time = self.core.time;
        Ok(outcome_status(
            self.core
                .model
                .completed_integrator_step(time, &self.logger),
        ))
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

    static STATES: [ContinuousState; 1] = [ContinuousState {
        state: 0,
        derivative: 1,
        nominal: 1.0,
    }];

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
