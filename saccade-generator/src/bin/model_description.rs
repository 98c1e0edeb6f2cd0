//! Prints the generator's modelDescription.xml, generated from its variable table (used by
//! fmu-build), or with `--markdown` the variable table as it appears in the README.

fn main() {
    let info = <saccade_generator::Generator as fmi2::Model>::info();
    if std::env::args().any(|a| a == "--markdown") {
        print!("{}", fmi2::schema::markdown_table(info));
    } else {
        print!("{}", fmi2::xml::model_description(info));
    }
}
