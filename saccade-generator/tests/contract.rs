//! The FMI 2.0 contract suite of the workspace (fmi2-contract) on saccade_generator.fmu's
//! library, with a 40 deg saccade and the antagonist floor on (the FMU state must keep the time
//! and the Boolean).

use fmi2_contract::Value;

fmi2_contract::contract_suite! {
    library: "saccade_generator",
    description: concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription/saccade_generator.xml"),
    parameters: &[("amplitude", Value::Real(40.0)), ("antagonist_floor", Value::Boolean(true))],
    other_library: ("eye", concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription/eye.xml")),
}
