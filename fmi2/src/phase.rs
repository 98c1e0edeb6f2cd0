//! The phases of the FMI 2.0 state machines, with the codes they have in serialized FMU
//! states.

/// The states of the FMI 2.0 state machines (co-simulation §4.2.4, Model Exchange §3.2.3) that
/// this crate uses.
///
/// fmi2DoStep never returns fmi2Pending (steps are synchronous), so stepInProgress and
/// stepCanceled are never entered; a discarded step restores the state before it, so the
/// instance stays in `StepComplete` at the same communication point (see docs/fmi-support.md).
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
