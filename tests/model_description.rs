//! The committed modelDescription/eye.xml and modelDescription/fmi3/eye.xml must be exactly what
//! the variable table generates.

use std::path::Path;

#[test]
fn committed_model_description_matches_the_variable_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription/eye.xml");
    fmi2::check_committed_description::<eye::Plant>(&path).unwrap();
}

#[test]
fn committed_fmi3_model_description_matches_the_variable_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription/fmi3/eye.xml");
    fmi3::check_committed_description::<eye::Plant>(&path).unwrap();
}

#[test]
fn every_variable_appears_once_with_its_value_reference_and_start() {
    let generated = fmi2::xml::model_description(<eye::Plant as fmi2::Model>::info());
    for variable in eye::variables::VARIABLES.iter() {
        let start = variable.start.map(|s| match s {
            fmi2::Value::Real(v) => format!("{v:?}"),
            other => other.to_string(),
        });
        let needle = format!(
            "name=\"{}\" valueReference=\"{}\"",
            variable.name, variable.value_reference
        );
        assert_eq!(generated.matches(&needle).count(), 1, "{needle}");
        if let Some(start) = start {
            let element_start = generated.find(&needle).unwrap();
            let element = &generated[element_start..];
            let element = &element[..element.find("</ScalarVariable>").unwrap()];
            assert!(element.contains(&format!("start=\"{start}\"")), "{element}");
        }
    }
}

#[test]
fn docs_variable_table_matches_the_variable_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/variables.md");
    let docs = std::fs::read_to_string(&path).expect("docs/variables.md");
    let table = fmi2::schema::markdown_table(<eye::Plant as fmi2::Model>::info());
    assert!(
        docs.contains(&table),
        "docs/variables.md's eye table is stale; replace it with the output of \
         `cargo run -q --bin eye-model-description -- --markdown`:\n{table}"
    );
}
