//! The generator's variable table: the one place where each FMU variable (name, value reference,
//! causality, unit, start value, admissible range, and how it maps onto [`Generator`]) is
//! declared. Getters, setters, start values, range checks and modelDescription.xml derive from it.

use fmi2::{Bound, DefaultExperiment, EnumerationItem, ModelInfo, SimpleType, Unit, Variable};

use crate::Generator;
use crate::pulse_step::{Law, SaccadeCommand};

/// GUID of this build of the interface; change it whenever the variable table changes.
pub const GUID: &str = "{3c9e4b71-52d8-4f0a-b6e2-9a1d7c5f0e41}";

use fmi2::schema::units;

/// UnitDefinitions (the same names and factors as the plant's).
pub static UNITS: [Unit; 5] = [
    units::SECOND,
    units::DEG,
    units::GF,
    SECOND_PER_DEG,
    SECOND_PER_DEG2,
];

/// Seconds per degree (the human law's width slope).
pub const SECOND_PER_DEG: Unit = Unit::new("s/deg", 0, 0, 1, -1, 1.0 / fmi2::schema::DEGREE);

/// Seconds per square degree (the human law's width curvature).
pub const SECOND_PER_DEG2: Unit = Unit::new(
    "s/deg2",
    0,
    0,
    1,
    -2,
    1.0 / (fmi2::schema::DEGREE * fmi2::schema::DEGREE),
);

/// The pulse–step laws (enumeration type `Law`, values in the order of [`Law::ALL`]).
pub const LAW: SimpleType = SimpleType::enumeration(
    "Law",
    &[
        EnumerationItem::new(
            "seed",
            "the seed's law (docs/model.md 4.2): the paper's figures; too fast above 15 deg",
        ),
        EnumerationItem::new(
            "human",
            "fitted to the human main sequence (docs/human-saccades.md); coefficients human_*",
        ),
    ],
);

/// TypeDefinitions.
pub static TYPES: [SimpleType; 6] = [
    SimpleType::new("Angle", "Angle", "deg"),
    SimpleType::new("Force", "Force", "gf"),
    SimpleType::new("Time", "Time", "s"),
    SimpleType::new("TimePerAngle", "TimePerAngle", "s/deg"),
    SimpleType::new("TimePerAngleSquared", "TimePerAngleSquared", "s/deg2"),
    LAW,
];

use fmi2::Variability::Fixed;
use fmi2::declare::{calculated_parameter, output, parameter};

/// The saccade command's defaults (start values of the parameters).
const C: SaccadeCommand = SaccadeCommand::DEFAULT;

/// Number of variables.
pub const VARIABLE_COUNT: usize = 24;

/// ModelVariables, in document order.
pub static VARIABLES: [Variable<Generator>; VARIABLE_COUNT] = [
    output(
        "N1",
        1,
        "Neural drive of muscle 1 (agonist of a positive saccade); connect to the plant's N1",
    )
    .real_at_time("Force", |g: &Generator, t| g.drives(t).0),
    output(
        "N2",
        2,
        "Neural drive of muscle 2 (agonist of a negative saccade); connect to the plant's N2",
    )
    .real_at_time("Force", |g: &Generator, t| g.drives(t).1),
    parameter(
        "amplitude",
        100,
        Fixed,
        "Saccade amplitude A: positive towards muscle 1; negative towards muscle 2 (the muscles' roles swap)",
    )
    .real(
        "Angle",
        C.amplitude,
        Bound::Range(-50.0, 50.0),
        |g: &Generator| g.command.amplitude,
        |g, v| g.command.amplitude = v,
    ),
    parameter(
        "onset",
        101,
        Fixed,
        "Start of the agonist pulse and of the antagonist pause (simulation time)",
    )
    .real(
        "Time",
        C.onset,
        Bound::NonNegative,
        |g: &Generator| g.command.onset,
        |g, v| g.command.onset = v,
    ),
    parameter(
        "pulse_width",
        102,
        Fixed,
        "Agonist pulse width T1; 0 = the law's width (seed: (10 + |A|) ms). The antagonist pause lasts T1 + 6 ms (human law: T1 + 6 ms S)",
    )
    .real(
        "Time",
        C.pulse_width,
        Bound::NonNegative,
        |g: &Generator| g.command.pulse_width,
        |g, v| g.command.pulse_width = v,
    ),
    parameter(
        "pulse_max",
        103,
        Fixed,
        "Cap on the agonist pulse height; 0 = no cap (the law's height, seed: 55 + 11|A|). The width stays the law's, so above the cap the width alone codes the amplitude",
    )
    .real(
        "Force",
        C.pulse_max,
        Bound::NonNegative,
        |g: &Generator| g.command.pulse_max,
        |g, v| g.command.pulse_max = v,
    ),
    parameter(
        "antagonist_floor",
        104,
        Fixed,
        "true = floor the antagonist step at 0 and add the deficit to the agonist step (keeps N1s - N2s = 3.09|A|); false = the seed's 20.6 - 0.74|A|, negative above 27.8 deg. Seed law only (the human law's antagonist step is never negative)",
    )
    .boolean(
        C.antagonist_floor,
        |g: &Generator| g.command.antagonist_floor,
        |g, v| g.command.antagonist_floor = v,
    ),
    parameter(
        "N0",
        105,
        Fixed,
        "Drive of both muscles at rest (the plant's N0)",
    )
    .real(
        "Force",
        C.primary_drive,
        Bound::NonNegative,
        |g: &Generator| g.command.primary_drive,
        |g, v| g.command.primary_drive = v,
    ),
    parameter(
        "law",
        106,
        Fixed,
        "Which law codes the amplitude: seed (the paper's, default) or human (fitted to the human main sequence)",
    )
    .enumeration(
        &LAW,
        1,
        |g: &Generator| g.command.law.value(),
        |g, v| g.command.law = Law::from_value(v),
    ),
    parameter(
        "human_burst_max",
        110,
        Fixed,
        "Human law: pulse height above N0 once the burst has saturated; pulse = N0 + human_burst_max S, S = 1 - exp(-|A| / human_burst_saturation)",
    )
    .real(
        "Force",
        C.human.burst_max,
        Bound::NonNegative,
        |g: &Generator| g.command.human.burst_max,
        |g, v| g.command.human.burst_max = v,
    ),
    parameter(
        "human_burst_saturation",
        111,
        Fixed,
        "Human law: amplitude scale of the burst's saturation S (also of the antagonist pause's extension 6 ms S)",
    )
    .real(
        "Angle",
        C.human.burst_saturation,
        Bound::Positive,
        |g: &Generator| g.command.human.burst_saturation,
        |g, v| g.command.human.burst_saturation = v,
    ),
    parameter(
        "human_width_build",
        112,
        Fixed,
        "Human law: part of the pulse width that builds up over the first degrees; T1 = human_width_build (1 - exp(-|A| / human_width_build_saturation)) + human_width_slope |A| + human_width_curvature A^2",
    )
    .real(
        "Time",
        C.human.width_build,
        Bound::NonNegative,
        |g: &Generator| g.command.human.width_build,
        |g, v| g.command.human.width_build = v,
    ),
    parameter(
        "human_width_build_saturation",
        113,
        Fixed,
        "Human law: amplitude scale over which human_width_build builds up",
    )
    .real(
        "Angle",
        C.human.width_build_saturation,
        Bound::Positive,
        |g: &Generator| g.command.human.width_build_saturation,
        |g, v| g.command.human.width_build_saturation = v,
    ),
    parameter(
        "human_width_slope",
        114,
        Fixed,
        "Human law: linear growth of the pulse width with the amplitude",
    )
    .real(
        "TimePerAngle",
        C.human.width_slope,
        Bound::NonNegative,
        |g: &Generator| g.command.human.width_slope,
        |g, v| g.command.human.width_slope = v,
    ),
    parameter(
        "human_width_curvature",
        115,
        Fixed,
        "Human law: quadratic growth of the pulse width with the amplitude",
    )
    .real(
        "TimePerAngleSquared",
        C.human.width_curvature,
        Bound::NonNegative,
        |g: &Generator| g.command.human.width_curvature,
        |g, v| g.command.human.width_curvature = v,
    ),
    calculated_parameter(
        "tau1_act",
        200,
        "Plant time constant for this saccade: bind to the plant's tau1_act (agonist: seed law (11.7 - 0.2|A|) ms, human law 12 ms, if muscle 1 is the agonist; else 1.9 ms)",
    )
    .real("Time", |g: &Generator| g.plant_time_constants().tau1_act),
    calculated_parameter(
        "tau1_deact",
        201,
        "Plant time constant for this saccade: bind to the plant's tau1_deact (2.0 ms agonist, 2.4 ms antagonist)",
    )
    .real("Time", |g: &Generator| g.plant_time_constants().tau1_deact),
    calculated_parameter(
        "tau2_act",
        202,
        "Plant time constant for this saccade: bind to the plant's tau2_act (agonist: seed law (11.7 - 0.2|A|) ms, human law 12 ms, if muscle 2 is the agonist; else 1.9 ms)",
    )
    .real("Time", |g: &Generator| g.plant_time_constants().tau2_act),
    calculated_parameter(
        "tau2_deact",
        203,
        "Plant time constant for this saccade: bind to the plant's tau2_deact (2.0 ms agonist, 2.4 ms antagonist)",
    )
    .real("Time", |g: &Generator| g.plant_time_constants().tau2_deact),
    calculated_parameter(
        "pulse_height",
        210,
        "Agonist pulse height in force (after the cap)",
    )
    .real("Force", |g: &Generator| g.pulse_step().agonist_pulse),
    calculated_parameter("pulse_duration", 211, "Agonist pulse width T1")
        .real("Time", |g: &Generator| g.pulse_step().pulse_duration),
    calculated_parameter("pause_duration", 212, "Antagonist pause T2 = T1 + 6 ms (human law: T1 + 6 ms S)")
        .real("Time", |g: &Generator| g.pulse_step().pause_duration),
    calculated_parameter("agonist_step", 213, "Agonist drive after the pulse")
        .real("Force", |g: &Generator| g.pulse_step().agonist_step),
    calculated_parameter(
        "antagonist_step",
        214,
        "Antagonist drive after the pause (the plant uses max(N, 0))",
    )
    .real("Force", |g: &Generator| g.pulse_step().antagonist_step),
];

/// Everything modelDescription.xml says about the generator.
pub static INFO: ModelInfo<Generator> = ModelInfo {
    model_name: "saccade_generator",
    model_identifier: "saccade_generator",
    guid: GUID,
    description: "Pulse-step saccade generator (Martin & Schovanec 1998, section 4.2 of docs/model.md): \
                  neural drives N1, N2 of the eye plant's two recti for one saccade, with an \
                  optional pulse-height cap and antagonist floor",
    version: env!("CARGO_PKG_VERSION"),
    license: "MIT OR Apache-2.0",
    units: &UNITS,
    types: &TYPES,
    // stop: the same as the plant's and saccade.ssp's
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.5,
        step_size: 1e-3,
    },
    variables: &VARIABLES,
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GeneratorError;
    use fmi2::Model;

    #[test]
    fn the_variable_table_is_consistent() {
        let problems = fmi2::table_problems::<Generator>();
        assert!(problems.is_empty(), "{problems:#?}");
    }

    #[test]
    fn outputs_follow_time_and_amplitude_sign() {
        let mut generator = Generator::new();
        let read =
            |g: &Generator, name: &str, t: f64| match INFO.variable_named(name).unwrap().read(g, t)
            {
                fmi2::Value::Real(v) => v,
                other => panic!("{name} = {other:?} is not a Real"),
            };
        let drives = |g: &Generator, t| (read(g, "N1", t), read(g, "N2", t));
        assert_eq!(drives(&generator, 0.0), (20.6, 20.6));
        assert_eq!(drives(&generator, 0.06), (165.0, 0.5));
        generator.command.amplitude = -10.0;
        assert_eq!(drives(&generator, 0.06), (0.5, 165.0));
        assert!((read(&generator, "tau2_act", 0.0) - 9.7e-3).abs() < 1e-15);
    }

    #[test]
    fn parameter_checks() {
        let mut generator = Generator::new();
        assert!(generator.check().is_ok());
        generator.command.antagonist_floor = true;
        generator.command.pulse_max = 40.0; // below the 44.1 gf step of 10 deg
        assert!(matches!(
            generator.check(),
            Err(GeneratorError::CapBelowStep { .. })
        ));
        generator.command.pulse_max = 250.0;
        assert!(generator.check().is_ok());
    }
}
