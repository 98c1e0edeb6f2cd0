//! The coupled saccade as an SSP 1.0 archive (`saccade.ssp`): the generator's N1, N2 connected
//! to the plant's inputs, the amplitude and the plant's activation time constants for it bound
//! on the two components (ParameterBindings with inline parameter sets, a 10 deg saccade).
//!
//! Every connection joins two components: stricter importers (libcosim) refuse connections to
//! the system's own connectors, and no master here applied them anyway (fmpy's runner and
//! fmucontainer take their parameter values from elsewhere). The DefaultExperiment carries the
//! Open Simulation Platform's fixed-step annotation, so that libcosim runs the archive as it is.
//!
//! The archive holds `SystemStructure.ssd` and the two FMUs under `resources/`. The SSD is
//! written with quick-xml and is deterministic.

use std::io::{self, Write};

use oculomotor_units::units;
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
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// Communication step of the OSP fixed-step annotation, s: divides the switch times of integer
/// amplitudes (model.md 4.2).
pub const BASE_STEP: f64 = 1e-3;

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

/// A connector: name, kind, unit.
type Connector = (&'static str, Kind, &'static str);

/// The bound parameters, the 10 deg saccade: (element, name, unit, value). The time constants
/// are what the generator calculates for 10 deg (and the plant's defaults); a test checks them
/// against the generator FMU. A user binding another amplitude binds the generator's
/// calculated time constants for it too (oculomotor_fmu does).
const BOUND_PARAMETERS: &[(&str, &str, &str, f64)] = &[
    (GENERATOR, "amplitude", "deg", 10.0),
    (EYE, "tau1_act", "s", 9.7e-3),
    (EYE, "tau1_deact", "s", 2.0e-3),
    (EYE, "tau2_act", "s", 1.9e-3),
    (EYE, "tau2_deact", "s", 2.4e-3),
];

/// Connectors of the generator besides its bound parameters.
const GENERATOR_CONNECTORS: &[Connector] =
    &[("N1", Kind::Output, "gf"), ("N2", Kind::Output, "gf")];

/// Connectors of the plant besides its bound parameters: the drives and every output.
const EYE_CONNECTORS: &[Connector] = &[
    ("N1", Kind::Input, "gf"),
    ("N2", Kind::Input, "gf"),
    ("theta", Kind::Output, "deg"),
    ("theta_dot", Kind::Output, "deg/s"),
    ("F_t1", Kind::Output, "gf"),
    ("F_t2", Kind::Output, "gf"),
    ("a1", Kind::Output, "gf"),
    ("a2", Kind::Output, "gf"),
];

/// The units of the SSD's connectors: the FMUs' own (oculomotor-units), so that names and
/// factors agree with their modelDescription.xml.
const UNITS: [fmu_core::Unit; 5] = [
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
            for &(name, kind, unit) in list {
                w.create_element("ssd:Connector")
                    .with_attributes([("name", name), ("kind", kind.as_str())])
                    .write_inner_content(|w| {
                        w.create_element("ssc:Real")
                            .with_attribute(("unit", unit))
                            .write_empty()?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

/// One component: its bound parameters as connectors, then `extra`, then the binding.
fn component(
    w: &mut Writer<Vec<u8>>,
    name: &str,
    fmu: &str,
    extra: &[Connector],
) -> io::Result<()> {
    let source = format!("resources/{fmu}.fmu");
    let bound: Vec<_> = BOUND_PARAMETERS.iter().filter(|p| p.0 == name).collect();
    let mut list: Vec<Connector> = bound
        .iter()
        .map(|&&(_, parameter, unit, _)| (parameter, Kind::Parameter, unit))
        .collect();
    list.extend_from_slice(extra);
    w.create_element("ssd:Component")
        .with_attributes([
            ("name", name),
            ("type", "application/x-fmu-sharedlibrary"),
            ("source", source.as_str()),
            ("implementation", "CoSimulation"),
        ])
        .write_inner_content(|w| {
            connectors(w, &list)?;
            parameter_binding(w, &format!("{name}_10deg"), &bound)
        })?;
    Ok(())
}

fn connection(w: &mut Writer<Vec<u8>>, start: (&str, &str), end: (&str, &str)) -> io::Result<()> {
    w.create_element("ssd:Connection")
        .with_attributes([
            ("startElement", start.0),
            ("startConnector", start.1),
            ("endElement", end.0),
            ("endConnector", end.1),
        ])
        .write_empty()?;
    Ok(())
}

fn write_system(w: &mut Writer<Vec<u8>>, stop_time: f64) -> io::Result<()> {
    w.create_element("ssd:System")
        .with_attributes([
            ("name", SYSTEM_NAME),
            (
                "description",
                "Pulse-step saccade generator driving the horizontal eye plant: generator.N1 -> \
                 eye.N1, generator.N2 -> eye.N2; a 10 deg saccade, the plant's time constants \
                 bound to the generator's for it",
            ),
        ])
        .write_inner_content(|w| {
            w.create_element("ssd:Elements").write_inner_content(|w| {
                component(w, GENERATOR, "saccade_generator", GENERATOR_CONNECTORS)?;
                component(w, EYE, "eye", EYE_CONNECTORS)
            })?;
            w.create_element("ssd:Connections")
                .write_inner_content(|w| {
                    for drive in ["N1", "N2"] {
                        connection(w, (GENERATOR, drive), (EYE, drive))?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    write_units(w)?;
    let step = real(BASE_STEP);
    w.create_element("ssd:DefaultExperiment")
        .with_attributes([("startTime", "0.0"), ("stopTime", real(stop_time).as_str())])
        .write_inner_content(|w| {
            w.create_element("ssd:Annotations")
                .write_inner_content(|w| {
                    w.create_element("ssc:Annotation")
                        .with_attribute(("type", "com.opensimulationplatform"))
                        .write_inner_content(|w| {
                            w.create_element("osp:Algorithm").write_inner_content(|w| {
                                w.create_element("osp:FixedStepAlgorithm")
                                    .with_attribute(("baseStepSize", step.as_str()))
                                    .write_empty()?;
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

/// A component's bound values as an inline parameter set.
fn parameter_binding(
    w: &mut Writer<Vec<u8>>,
    set_name: &str,
    bound: &[&(&str, &str, &str, f64)],
) -> io::Result<()> {
    w.create_element("ssd:ParameterBindings")
        .write_inner_content(|w| {
            w.create_element("ssd:ParameterBinding")
                .write_inner_content(|w| {
                    w.create_element("ssd:ParameterValues")
                        .write_inner_content(|w| {
                            w.create_element("ssv:ParameterSet")
                                .with_attributes([("version", "1.0"), ("name", set_name)])
                                .write_inner_content(|w| {
                                    w.create_element("ssv:Parameters")
                                        .write_inner_content(|w| parameters(w, bound))?;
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

fn parameters(w: &mut Writer<Vec<u8>>, bound: &[&(&str, &str, &str, f64)]) -> io::Result<()> {
    for &&(_, name, unit, value) in bound {
        w.create_element("ssv:Parameter")
            .with_attribute(("name", name))
            .write_inner_content(|w| {
                w.create_element("ssv:Real")
                    .with_attributes([("value", real(value).as_str()), ("unit", unit)])
                    .write_empty()?;
                Ok(())
            })?;
    }
    Ok(())
}

fn write_units(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("ssd:Units").write_inner_content(|w| {
        for unit in &UNITS {
            fmu_core::schema::xml::write_unit(w, "ssc:Unit", "ssc:BaseUnit", unit)?;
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
                ("xmlns:osp", NS_OSP),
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
    fn every_connection_joins_two_components() {
        let ssd = system_structure(0.5);
        for drive in ["N1", "N2"] {
            let needle = format!(
                "startElement=\"generator\" startConnector=\"{drive}\" endElement=\"eye\" \
                 endConnector=\"{drive}\""
            );
            assert_eq!(ssd.matches(&needle).count(), 1, "{needle}\n{ssd}");
        }
        assert_eq!(ssd.matches("<ssd:Connection ").count(), 2, "{ssd}");
        assert_eq!(ssd.matches("startElement=").count(), 2);
        assert_eq!(ssd.matches("endElement=").count(), 2);
    }

    #[test]
    fn every_bound_parameter_is_a_connector_of_its_component() {
        let ssd = system_structure(0.5);
        for &(element, name, ..) in BOUND_PARAMETERS {
            let component = ssd
                .split("<ssd:Component ")
                .find(|c| c.starts_with(&format!("name=\"{element}\"")))
                .expect("component");
            assert!(
                component.contains(&format!(
                    "<ssd:Connector name=\"{name}\" kind=\"parameter\">"
                )),
                "{name}"
            );
            assert!(
                component.contains(&format!("<ssv:Parameter name=\"{name}\">")),
                "{name}"
            );
        }
        assert!(ssd.contains("<ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"0.5\">"));
        assert!(ssd.contains("<osp:FixedStepAlgorithm baseStepSize=\"0.001\"/>"));
    }
}
