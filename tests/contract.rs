//! The FMI 2.0 contract suite of the workspace (fmi-contract) on eye.fmu's library.

fmi_contract::contract_suite! {
    library: "eye",
    description: concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/eye.xml"),
    parameters: &[],
    other_library: ("decay", concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/decay.xml")),
}
