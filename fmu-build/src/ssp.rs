//! The coupled saccade as an SSP 1.0 archive (`saccade.ssp`): the generator's N1, N2 connected
//! to the plant's inputs, the saccade parameters and the plant's activation time constants
//! exposed as system parameters, and the eye's outputs as system outputs.
//!
//! The archive holds `SystemStructure.ssd` and the two FMUs under `resources/`. The SSD is
//! written with quick-xml and is deterministic.

use std::io::{self, Write};

use fmi2::schema::units;
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};
use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

/// Name of the system (and of the container FMU that fmucontainer makes from the SSP).
pub const SYSTEM_NAME: &str = "saccade";

/// Element name of the generator in the SSD.
pub const GENERATOR: &str = "generator";

/// Element name of the plant in the SSD.
pub const EYE: &str = "eye";

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// SSP connector kinds used here.
#[derive(Clone, Copy)]
enum Kind {
    Input,
    Output,
    Parameter,
}

impl Kind {
    fn as_str(self) -> &'static str {
        match self {
            Kind::Input => "input",
            Kind::Output => "output",
            Kind::Parameter => "parameter",
        }
    }
}

/// A connector: name, kind, unit, description.
type Connector = (&'static str, Kind, &'static str, &'static str);

/// System parameters: each is connected to the generator's or the plant's parameter of the
/// same name; the value is the 10 deg default written into the system's ParameterBinding.
const SYSTEM_PARAMETERS: &[(&str, &str, &str, f64, &str)] = &[
    (
        "amplitude",
        GENERATOR,
        "deg",
        10.0,
        "Saccade amplitude, deg; negative towards muscle 2",
    ),
    ("onset", GENERATOR, "s", 0.05, "Start of the pulse, s"),
    (
        "pulse_width",
        GENERATOR,
        "s",
        0.0,
        "Agonist pulse width, s; 0 = seed law (10 + |A|) ms",
    ),
    (
        "pulse_max",
        GENERATOR,
        "gf",
        0.0,
        "Cap on the agonist pulse height, gf; 0 = no cap",
    ),
    (
        "antagonist_floor",
        GENERATOR,
        "1",
        0.0,
        "true = floor the antagonist step at 0 (deficit added to the agonist step)",
    ),
    (
        "tau1_act",
        EYE,
        "s",
        9.7e-3,
        "Plant time constant; set to the generator's calculated tau1_act for the amplitude",
    ),
    (
        "tau1_deact",
        EYE,
        "s",
        2.0e-3,
        "Plant time constant; set to the generator's calculated tau1_deact",
    ),
    (
        "tau2_act",
        EYE,
        "s",
        1.9e-3,
        "Plant time constant; set to the generator's calculated tau2_act",
    ),
    (
        "tau2_deact",
        EYE,
        "s",
        2.4e-3,
        "Plant time constant; set to the generator's calculated tau2_deact",
    ),
];

/// System outputs: each is the plant's (or the generator's) output of the same name.
const SYSTEM_OUTPUTS: &[(&str, &str, &str)] = &[
    ("theta", EYE, "deg"),
    ("theta_dot", EYE, "deg/s"),
    ("F_t1", EYE, "gf"),
    ("F_t2", EYE, "gf"),
    ("a1", EYE, "gf"),
    ("a2", EYE, "gf"),
];

/// System parameters of FMI type Boolean (their value in the table is 0 for false, 1 for true).
const BOOLEAN_PARAMETERS: &[&str] = &["antagonist_floor"];

/// A unit: name, SI base-unit exponents, factor to SI.
/// The units of the SSD's connectors: the FMUs' own (fmi2's shared units), so that names and
/// factors agree with their modelDescription.xml.
const UNITS: [fmi2::Unit; 5] = [
    units::ONE,
    units::SECOND,
    units::DEG,
    units::DEG_PER_S,
    units::GF,
];

fn real(value: f64) -> String {
    format!("{value:?}")
}

fn connectors(w: &mut Writer<Vec<u8>>, list: &[Connector]) -> io::Result<()> {
    w.create_element("ssd:Connectors")
        .write_inner_content(|w| {
            for &(name, kind, unit, description) in list {
                let mut element = w
                    .create_element("ssd:Connector")
                    .with_attribute(("name", name));
                if !description.is_empty() {
                    element = element.with_attribute(("description", description));
                }
                element
                    .with_attribute(("kind", kind.as_str()))
                    .write_inner_content(|w| {
                        if BOOLEAN_PARAMETERS.contains(&name) {
                            w.create_element("ssc:Boolean").write_empty()?;
                        } else {
                            w.create_element("ssc:Real")
                                .with_attribute(("unit", unit))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

fn component(w: &mut Writer<Vec<u8>>, name: &str, fmu: &str, list: &[Connector]) -> io::Result<()> {
    let source = format!("resources/{fmu}.fmu");
    w.create_element("ssd:Component")
        .with_attributes([
            ("name", name),
            ("type", "application/x-fmu-sharedlibrary"),
            ("source", source.as_str()),
            ("implementation", "CoSimulation"),
        ])
        .write_inner_content(|w| connectors(w, list))?;
    Ok(())
}

fn connection(
    w: &mut Writer<Vec<u8>>,
    start: (Option<&str>, &str),
    end: (Option<&str>, &str),
) -> io::Result<()> {
    let mut element = w.create_element("ssd:Connection");
    if let Some(element_name) = start.0 {
        element = element.with_attribute(("startElement", element_name));
    }
    element = element.with_attribute(("startConnector", start.1));
    if let Some(element_name) = end.0 {
        element = element.with_attribute(("endElement", element_name));
    }
    element
        .with_attribute(("endConnector", end.1))
        .write_empty()?;
    Ok(())
}

/// The connectors of one element: its parameters exposed by the system, then `extra`.
fn element_connectors(element: &str, extra: &[Connector]) -> Vec<Connector> {
    let mut list: Vec<Connector> = SYSTEM_PARAMETERS
        .iter()
        .filter(|p| p.1 == element)
        .map(|&(name, _, unit, _, _)| (name, Kind::Parameter, unit, ""))
        .collect();
    list.extend_from_slice(extra);
    list.extend(
        SYSTEM_OUTPUTS
            .iter()
            .filter(|o| o.1 == element)
            .map(|&(name, _, unit)| (name, Kind::Output, unit, "")),
    );
    list
}

fn write_system(w: &mut Writer<Vec<u8>>, stop_time: f64) -> io::Result<()> {
    w.create_element("ssd:System")
        .with_attributes([
            ("name", SYSTEM_NAME),
            (
                "description",
                "Pulse-step saccade generator driving the horizontal eye plant: generator.N1 -> \
                 eye.N1, generator.N2 -> eye.N2",
            ),
        ])
        .write_inner_content(|w| {
            let mut system: Vec<Connector> = SYSTEM_PARAMETERS
                .iter()
                .map(|&(name, _, unit, _, description)| (name, Kind::Parameter, unit, description))
                .collect();
            system.extend(
                SYSTEM_OUTPUTS
                    .iter()
                    .map(|&(name, _, unit)| (name, Kind::Output, unit, "")),
            );
            connectors(w, &system)?;
            parameter_binding(w)?;
            w.create_element("ssd:Elements").write_inner_content(|w| {
                component(
                    w,
                    GENERATOR,
                    "saccade_generator",
                    &element_connectors(
                        GENERATOR,
                        &[
                            ("N1", Kind::Output, "gf", ""),
                            ("N2", Kind::Output, "gf", ""),
                        ],
                    ),
                )?;
                component(
                    w,
                    EYE,
                    "eye",
                    &element_connectors(
                        EYE,
                        &[("N1", Kind::Input, "gf", ""), ("N2", Kind::Input, "gf", "")],
                    ),
                )
            })?;
            w.create_element("ssd:Connections")
                .write_inner_content(|w| {
                    for drive in ["N1", "N2"] {
                        connection(w, (Some(GENERATOR), drive), (Some(EYE), drive))?;
                    }
                    for &(name, element, ..) in SYSTEM_PARAMETERS {
                        connection(w, (None, name), (Some(element), name))?;
                    }
                    for &(name, element, _) in SYSTEM_OUTPUTS {
                        connection(w, (Some(element), name), (None, name))?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    write_units(w)?;
    w.create_element("ssd:DefaultExperiment")
        .with_attributes([("startTime", "0.0"), ("stopTime", real(stop_time).as_str())])
        .write_empty()?;
    Ok(())
}

/// The system's defaults (a 10 deg saccade) as an inline parameter set.
fn parameter_binding(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("ssd:ParameterBindings")
        .write_inner_content(|w| {
            w.create_element("ssd:ParameterBinding")
                .write_inner_content(|w| {
                    w.create_element("ssd:ParameterValues")
                        .write_inner_content(|w| {
                            w.create_element("ssv:ParameterSet")
                                .with_attributes([("version", "1.0"), ("name", "saccade_10deg")])
                                .write_inner_content(|w| {
                                    w.create_element("ssv:Parameters").write_inner_content(
                                        |w| {
                                            for &(name, _, unit, value, _) in SYSTEM_PARAMETERS {
                                                w.create_element("ssv:Parameter")
                                                    .with_attribute(("name", name))
                                                    .write_inner_content(|w| {
                                                        if BOOLEAN_PARAMETERS.contains(&name) {
                                                            let flag = if value != 0.0 {
                                                                "true"
                                                            } else {
                                                                "false"
                                                            };
                                                            w.create_element("ssv:Boolean")
                                                                .with_attribute(("value", flag))
                                                                .write_empty()?;
                                                        } else {
                                                            w.create_element("ssv:Real")
                                                                .with_attributes([
                                                                    ("value", real(value).as_str()),
                                                                    ("unit", unit),
                                                                ])
                                                                .write_empty()?;
                                                        }
                                                        Ok(())
                                                    })?;
                                            }
                                            Ok(())
                                        },
                                    )?;
                                    Ok(())
                                })?;
                            Ok(())
                        })?;
                    Ok(())
                })?;
            Ok(())
        })?;
    Ok(())
}

fn write_units(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("ssd:Units").write_inner_content(|w| {
        for unit in &UNITS {
            fmi2::xml::write_unit(w, "ssc:Unit", "ssc:BaseUnit", unit)?;
        }
        Ok(())
    })?;
    Ok(())
}

/// The SystemStructure.ssd of the coupled saccade.
pub fn system_structure(stop_time: f64) -> String {
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', 2);
    let result: io::Result<()> = (|| {
        writer.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        writer
            .create_element("ssd:SystemStructureDescription")
            .with_attributes([
                ("xmlns:ssc", NS_SSC),
                ("xmlns:ssd", NS_SSD),
                ("xmlns:ssv", NS_SSV),
                ("version", "1.0"),
                ("name", SYSTEM_NAME),
                (
                    "generationTool",
                    concat!("oculomotor-fmu fmu-build ", env!("CARGO_PKG_VERSION")),
                ),
            ])
            .write_inner_content(|w| write_system(w, stop_time))?;
        Ok(())
    })();
    result.expect("writing to a Vec cannot fail");
    let mut text = String::from_utf8(writer.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

/// Writes the SSP archive: the SSD and the two FMUs (`(file stem, bytes)`) under `resources/`.
pub fn write_archive(
    out: impl Write + io::Seek,
    ssd: &str,
    fmus: &[(&str, Vec<u8>)],
) -> zip::result::ZipResult<()> {
    let mut zip = zip::ZipWriter::new(out);
    let deflated = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    zip.start_file("SystemStructure.ssd", deflated)?;
    zip.write_all(ssd.as_bytes())?;
    // The FMUs are zip files already; stored, not compressed again.
    let stored = SimpleFileOptions::default().compression_method(CompressionMethod::Stored);
    for (stem, bytes) in fmus {
        zip.start_file(format!("resources/{stem}.fmu"), stored)?;
        zip.write_all(bytes)?;
    }
    zip.finish()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_element_input_is_connected_once() {
        let ssd = system_structure(0.3);
        for drive in ["N1", "N2"] {
            let needle = format!(
                "startElement=\"generator\" startConnector=\"{drive}\" endElement=\"eye\" \
                 endConnector=\"{drive}\""
            );
            assert_eq!(ssd.matches(&needle).count(), 1, "{needle}\n{ssd}");
        }
    }

    #[test]
    fn every_system_parameter_reaches_its_element() {
        let ssd = system_structure(0.3);
        for &(name, element, ..) in SYSTEM_PARAMETERS {
            let needle = format!(
                "startConnector=\"{name}\" endElement=\"{element}\" endConnector=\"{name}\""
            );
            assert_eq!(ssd.matches(&needle).count(), 1, "{needle}");
        }
        assert!(ssd.contains("<ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"0.3\"/>"));
    }
}
