//! The FMI 2.0 co-simulation slave side, written once for every FMU of this workspace.
//!
//! An FMU implements [`Model`] (pure, safe Rust: its variable table, initialization and one
//! communication step) and invokes [`export_fmi2!`] once in its cdylib. This crate supplies the
//! rest: the instance with its state machine ([`instance`]), logging through the host's callback,
//! value-reference dispatch from the variable table ([`schema`]), the modelDescription.xml writer
//! ([`xml`]) and the `extern "C"` shell ([`ffi`]), which is the only place with `unsafe`.

pub mod ffi;
pub mod instance;
pub mod schema;
pub mod xml;

pub use fmi_sys::fmi2 as sys;
pub use instance::{Fmi2Error, Instance, Phase, Status};
pub use schema::{
    Bound, Causality, DefaultExperiment, Initial, LogCategory, ModelInfo, SimpleType, Unit,
    Variability, Variable,
};

/// Where a model sends its messages during a call (the host's logger, filtered by category).
pub trait Log {
    /// A warning, delivered under `logStatusWarning`.
    fn warning(&self, message: &str);
    /// A life-cycle event, delivered under `logEvents` when debug logging is on.
    fn event(&self, message: &str);
}

/// Outcome of a successful model call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// All well.
    Ok,
    /// Done, with a warning that was logged.
    Warning,
}

/// A model that this crate turns into an FMU. Implementations are plain data (the whole state of
/// the model in one `Clone` struct), so rollback after a failed step is a copy.
pub trait Model: Clone + Send + 'static {
    /// The error type of initialization and stepping (typed inside, mapped to status codes at the
    /// C boundary).
    type Error: std::error::Error;

    /// The FMU's static facts and variable table.
    fn info() -> &'static ModelInfo<Self>;

    /// A model with every variable at its start value (after fmi2Instantiate and fmi2Reset).
    fn new() -> Self;

    /// Recomputes the values that initialization calculates (the initial state, outputs) from the
    /// parameters in force. Called on entering initialization mode and after every value set
    /// before initialization ends, so that fmi2GetReal in initialization mode is consistent.
    fn update_initial_values(&mut self);

    /// Ends initialization: checks the parameters together and fixes the initial state.
    fn exit_initialization(&mut self, log: &dyn Log) -> Result<Outcome, Self::Error>;

    /// Advances the model from `time` by `step` seconds with the inputs in force. On error the
    /// caller discards `self` (it works on a copy), so a failed step changes nothing.
    fn do_step(&mut self, time: f64, step: f64, log: &dyn Log) -> Result<Outcome, Self::Error>;
}
