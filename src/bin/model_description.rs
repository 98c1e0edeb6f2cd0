//! Prints modelDescription.xml generated from the variable table (used by fmu-build), or with
//! `--markdown` the variable table as docs/ shows it.

fn main() {
    fmi2::model_description_tool::<eye::Plant>();
}
