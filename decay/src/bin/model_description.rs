//! Prints modelDescription.xml generated from the variable table, or with `--markdown` the table.

fn main() {
    fmi2::model_description_tool::<decay::Decay>();
}
