//! Prints the plant's modelDescription.xml, generated from its variable table (used by fmu-build).

fn main() {
    print!(
        "{}",
        fmi2::xml::model_description(<eye::Plant as fmi2::Model>::info())
    );
}
