//! The two FMI 2.0 interfaces.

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
