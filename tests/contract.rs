//! The FMI 2.0 and FMI 3.0 contract suites of the workspace (fmi-contract) on eye.fmu's library.

fmi_contract::contract_suite! {
    library: "eye",
    description: concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/eye.xml"),
    parameters: &[],
    other_library: ("decay", concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/decay.xml")),
}

fmi_contract::contract_suite_fmi3! {
    library: "eye",
    description: concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/fmi3/eye.xml"),
    fmi2_description: concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/eye.xml"),
    parameters: &[],
    other_library: ("decay", concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/fmi3/decay.xml")),
}
