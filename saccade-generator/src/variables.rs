//! The generator's variable table: the one place where each FMU variable (name, value reference,
//! causality, unit, start value, admissible range, and how it maps onto [`Generator`]) is
//! declared. Getters, setters, start values, range checks and modelDescription.xml derive from it.

use fmi2::{
    Bound, Causality, DefaultExperiment, Initial, ModelInfo, SimpleType, Unit, Variability,
    Variable,
};

use crate::Generator;
use crate::pulse_step::SaccadeCommand;

/// GUID of this build of the interface; change it whenever the variable table changes.
pub const GUID: &str = "{3c9e4b71-52d8-4f0a-b6e2-9a1d7c5f0e39}";

use fmi2::schema::units;

/// UnitDefinitions (the same names and factors as the plant's).
pub static UNITS: [Unit; 4] = [units::ONE, units::SECOND, units::DEG, units::GF];

/// TypeDefinitions.
pub static TYPES: [SimpleType; 4] = [
    SimpleType::new("Angle", "Angle", "deg"),
    SimpleType::new("Force", "Force", "gf"),
    SimpleType::new("Time", "Time", "s"),
    SimpleType::new("Flag", "Dimensionless", "1"),
];

/// A neural-drive output.
macro_rules! drive {
    ($name:literal, $vr:literal, $desc:literal, $pick:tt) => {
        Variable {
            name: $name,
            value_reference: $vr,
            description: $desc,
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            declared_type: "Force",
            start: None,
            bound: Bound::Finite,
            get: |g: &Generator| g.drives().$pick,
            set: None,
        }
    };
}

/// A parameter stored in the generator's [`SaccadeCommand`].
macro_rules! command {
    ($name:literal, $vr:literal, $ty:literal, $bound:expr, $desc:literal, $field:ident) => {
        Variable {
            name: $name,
            value_reference: $vr,
            description: $desc,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            declared_type: $ty,
            start: Some(SaccadeCommand::DEFAULT.$field),
            bound: $bound,
            get: |g: &Generator| g.command.$field,
            set: Some(|g: &mut Generator, v| g.command.$field = v),
        }
    };
}

/// A value calculated from the parameters at initialization.
macro_rules! calculated {
    ($name:literal, $vr:literal, $ty:literal, $desc:literal, |$g:ident| $get:expr) => {
        Variable {
            name: $name,
            value_reference: $vr,
            description: $desc,
            causality: Causality::CalculatedParameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Calculated),
            declared_type: $ty,
            start: None,
            bound: Bound::Finite,
            get: |$g: &Generator| $get,
            set: None,
        }
    };
}

/// Number of variables.
pub const VARIABLE_COUNT: usize = 17;

/// ModelVariables, in document order.
pub static VARIABLES: [Variable<Generator>; VARIABLE_COUNT] = [
    drive!(
        "N1",
        1,
        "Neural drive of muscle 1 (agonist of a positive saccade); connect to the plant's N1",
        0
    ),
    drive!(
        "N2",
        2,
        "Neural drive of muscle 2 (agonist of a negative saccade); connect to the plant's N2",
        1
    ),
    command!(
        "amplitude",
        100,
        "Angle",
        Bound::Range(-50.0, 50.0),
        "Saccade amplitude A: positive towards muscle 1; negative towards muscle 2 (the muscles' roles swap)",
        amplitude
    ),
    command!(
        "onset",
        101,
        "Time",
        Bound::NonNegative,
        "Start of the agonist pulse and of the antagonist pause (simulation time)",
        onset
    ),
    command!(
        "pulse_width",
        102,
        "Time",
        Bound::NonNegative,
        "Agonist pulse width T1; 0 = the seed's law (10 + |A|) ms. The antagonist pause lasts T1 + 6 ms",
        pulse_width
    ),
    command!(
        "pulse_max",
        103,
        "Force",
        Bound::NonNegative,
        "Cap on the agonist pulse height; 0 = no cap (the seed's 55 + 11|A|). The width stays (10 + |A|) ms, so above the cap the width alone codes the amplitude",
        pulse_max
    ),
    Variable {
        name: "antagonist_floor",
        value_reference: 104,
        description: "1 = floor the antagonist step at 0 and add the deficit to the agonist step (keeps N1s - N2s = 3.09|A|); 0 = the seed's 20.6 - 0.74|A|, negative above 27.8 deg",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        declared_type: "Flag",
        start: Some(0.0),
        bound: Bound::Range(0.0, 1.0),
        get: |g: &Generator| g.antagonist_floor_flag,
        set: Some(|g: &mut Generator, v| g.antagonist_floor_flag = v),
    },
    command!(
        "N0",
        105,
        "Force",
        Bound::NonNegative,
        "Drive of both muscles at rest (the plant's N0)",
        primary_drive
    ),
    calculated!(
        "tau1_act",
        200,
        "Time",
        "Plant time constant for this saccade: bind to the plant's tau1_act ((11.7 - 0.2|A|) ms if muscle 1 is the agonist, else 1.9 ms)",
        |g| g.plant_time_constants().tau1_act
    ),
    calculated!(
        "tau1_deact",
        201,
        "Time",
        "Plant time constant for this saccade: bind to the plant's tau1_deact (2.0 ms agonist, 2.4 ms antagonist)",
        |g| g.plant_time_constants().tau1_deact
    ),
    calculated!(
        "tau2_act",
        202,
        "Time",
        "Plant time constant for this saccade: bind to the plant's tau2_act ((11.7 - 0.2|A|) ms if muscle 2 is the agonist, else 1.9 ms)",
        |g| g.plant_time_constants().tau2_act
    ),
    calculated!(
        "tau2_deact",
        203,
        "Time",
        "Plant time constant for this saccade: bind to the plant's tau2_deact (2.0 ms agonist, 2.4 ms antagonist)",
        |g| g.plant_time_constants().tau2_deact
    ),
    calculated!(
        "pulse_height",
        210,
        "Force",
        "Agonist pulse height in force (after the cap)",
        |g| g.pulse_step().agonist_pulse
    ),
    calculated!(
        "pulse_duration",
        211,
        "Time",
        "Agonist pulse width T1",
        |g| g.pulse_step().pulse_duration
    ),
    calculated!(
        "pause_duration",
        212,
        "Time",
        "Antagonist pause T2 = T1 + 6 ms",
        |g| g.pulse_step().pause_duration
    ),
    calculated!(
        "agonist_step",
        213,
        "Force",
        "Agonist drive after the pulse",
        |g| g.pulse_step().agonist_step
    ),
    calculated!(
        "antagonist_step",
        214,
        "Force",
        "Antagonist drive after the pause (the plant uses max(N, 0))",
        |g| g.pulse_step().antagonist_step
    ),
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
        let n1 = INFO.variable_named("N1").unwrap().get;
        let n2 = INFO.variable_named("N2").unwrap().get;
        assert_eq!((n1(&generator), n2(&generator)), (20.6, 20.6));
        generator.time = 0.06;
        assert_eq!((n1(&generator), n2(&generator)), (165.0, 0.5));
        generator.command.amplitude = -10.0;
        assert_eq!((n1(&generator), n2(&generator)), (0.5, 165.0));
        let tau2_act = INFO.variable_named("tau2_act").unwrap().get;
        assert!((tau2_act(&generator) - 9.7e-3).abs() < 1e-15);
    }

    #[test]
    fn parameter_checks() {
        let mut generator = Generator::new();
        assert!(generator.check().is_ok());
        generator.antagonist_floor_flag = 0.5;
        assert!(matches!(
            generator.check(),
            Err(GeneratorError::NotAFlag { .. })
        ));
        generator.antagonist_floor_flag = 1.0;
        generator.command.pulse_max = 40.0; // below the 44.1 gf step of 10 deg
        assert!(matches!(
            generator.check(),
            Err(GeneratorError::CapBelowStep { .. })
        ));
        generator.command.pulse_max = 250.0;
        assert!(generator.check().is_ok());
    }
}
