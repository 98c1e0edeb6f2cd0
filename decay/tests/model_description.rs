//! The committed modelDescription/decay.xml is what the variable table generates.

#[test]
fn committed_model_description_matches_the_variable_table() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/decay.xml");
    fmi2::check_committed_description::<decay::Decay>(&path).unwrap();
}
