//! `saccade_generator`: the seed's pulse–step neural controller (docs/model.md §4.2) as an FMI
//! 2.0 co-simulation FMU whose outputs `N1`, `N2` drive the eye plant's inputs of the same names.
//!
//! - [`pulse_step`]: the law (pure, safe Rust; no FMI).
//! - [`variables`]: the FMU's variable table, the single source of truth for the interface.
//! - This file wires the law into the shared FMI layer ([`fmi2`]) and exports the fmi2* symbols.
//!
//! The outputs at a communication point `t` are the drives at `t` (right-continuous), so a
//! master that holds them over the next step (zero-order hold) applies each switch on the first
//! communication point at or after it. The plant's activation time constants that go with the
//! saccade are calculated parameters of the same names as the plant's (model.md §5).

pub mod pulse_step;
pub mod variables;

use fmi2::state::{StateReader, StateWriter};
use fmi2::{Interface, Log, ModelInfo, Outcome, Phase};

use pulse_step::{HumanCoefficients, Law, PlantTimeConstants, PulseStep, SaccadeCommand};

/// Why the generator refused its parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeneratorError {
    /// A pulse cap at or below the agonist step would make the "pulse" no pulse at all.
    #[error(
        "pulse_max = {pulse_max} gf must be 0 (no cap) or above the agonist step \
         {agonist_step} gf of this {amplitude} deg saccade"
    )]
    CapBelowStep {
        /// The cap, gf.
        pulse_max: f64,
        /// The agonist step, gf.
        agonist_step: f64,
        /// The amplitude, deg.
        amplitude: f64,
    },
}

/// The whole generator instance: its parameters, as set. Its outputs are functions of them and
/// of the time, which the FMI layer owns and passes to the getters (no copy here).
#[derive(Debug, Clone, PartialEq)]
pub struct Generator {
    /// The saccade asked for (amplitude, onset, options).
    pub command: SaccadeCommand,
}

impl Generator {
    /// The pulse–step of the parameters in force.
    pub fn pulse_step(&self) -> PulseStep {
        PulseStep::new(&self.command)
    }

    /// The plant time constants for the amplitude in force, s.
    pub fn plant_time_constants(&self) -> PlantTimeConstants {
        self.command.plant_time_constants()
    }

    /// The drives `(N1, N2)` at `time` (s), gf.
    pub fn drives(&self, time: f64) -> (f64, f64) {
        self.pulse_step().drives_at(time)
    }

    fn check(&self) -> Result<(), GeneratorError> {
        let pulse = self.pulse_step();
        let cap = self.command.pulse_max;
        if cap > 0.0 && cap <= pulse.agonist_step {
            return Err(GeneratorError::CapBelowStep {
                pulse_max: cap,
                agonist_step: pulse.agonist_step,
                amplitude: self.command.amplitude,
            });
        }
        Ok(())
    }
}

impl fmi2::Model for Generator {
    type Error = GeneratorError;

    fn info() -> &'static ModelInfo<Self> {
        &variables::INFO
    }

    fn new() -> Self {
        Generator {
            command: SaccadeCommand::DEFAULT,
        }
    }

    fn update_initial_values(&mut self) {}

    fn exit_initialization(&mut self, log: &dyn Log) -> Result<Outcome, GeneratorError> {
        self.check()?;
        let p = self.pulse_step();
        log.event(&format!(
            "{} deg saccade at {} s: agonist pulse {} gf for {} s, step {} gf; antagonist \
             pause {} s, step {} gf",
            self.command.amplitude,
            p.onset,
            p.agonist_pulse,
            p.pulse_duration,
            p.agonist_step,
            p.pause_duration,
            p.antagonist_step
        ));
        Ok(Outcome::Ok)
    }

    /// Nothing to integrate: the outputs are the drives at the layer's time.
    fn do_step(
        &mut self,
        _time: f64,
        _step: f64,
        _log: &dyn Log,
    ) -> Result<Outcome, GeneratorError> {
        Ok(Outcome::Ok)
    }

    /// Version 2: the parameters of [`SaccadeCommand`] in its order, the law as its
    /// enumeration value, then the six human coefficients in [`HumanCoefficients`]' order.
    const STATE_VERSION: u32 = 2;

    fn save(&self, out: &mut StateWriter) {
        let Generator { command } = self;
        let SaccadeCommand {
            amplitude,
            onset,
            pulse_width,
            pulse_max,
            antagonist_floor,
            primary_drive,
            law,
            human,
        } = command;
        out.f64s(&[*amplitude, *onset, *pulse_width, *pulse_max]);
        out.bool(*antagonist_floor);
        out.f64(*primary_drive);
        out.i32(law.value());
        let HumanCoefficients {
            burst_max,
            burst_saturation,
            width_build,
            width_build_saturation,
            width_slope,
            width_curvature,
        } = human;
        out.f64s(&[
            *burst_max,
            *burst_saturation,
            *width_build,
            *width_build_saturation,
            *width_slope,
            *width_curvature,
        ]);
    }

    fn load(input: &mut StateReader<'_>) -> Result<Self, String> {
        let [amplitude, onset, pulse_width, pulse_max] = input.f64s()?;
        let antagonist_floor = input.bool()?;
        let primary_drive = input.f64()?;
        let law = match input.i32()? {
            value @ (1 | 2) => Law::from_value(value),
            other => return Err(format!("law = {other} is no item of Law (1 seed, 2 human)")),
        };
        let mut coefficient = |what: &str| input.finite(what);
        let human = HumanCoefficients {
            burst_max: coefficient("human_burst_max")?,
            burst_saturation: coefficient("human_burst_saturation")?,
            width_build: coefficient("human_width_build")?,
            width_build_saturation: coefficient("human_width_build_saturation")?,
            width_slope: coefficient("human_width_slope")?,
            width_curvature: coefficient("human_width_curvature")?,
        };
        Ok(Generator {
            command: SaccadeCommand {
                amplitude,
                onset,
                pulse_width,
                pulse_max,
                antagonist_floor,
                primary_drive,
                law,
                human,
            },
        })
    }

    /// Parameters that initialization refuses are reachable only before it ends.
    fn check_reachable(&self, _interface: Interface, phase: Phase) -> Result<(), String> {
        match phase {
            Phase::Instantiated | Phase::InitializationMode => Ok(()),
            _ => self.check().map_err(|e| e.to_string()),
        }
    }
}

fmi2::export_fmi2!(Generator);

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2::instance::{Interface, Logger};

    #[test]
    fn outputs_follow_the_start_time_of_the_experiment() {
        // An experiment starting at 2 s: with the onset (vr 101) at 1 s the saccade is over
        // before the start, so the outputs in initialization are already the 10 deg step; with
        // the onset at 2.05 s they are at rest until then, then the pulse.
        let initialized = |onset: f64| {
            let mut instance = fmi2::Instance::<Generator>::new(
                "g".into(),
                Interface::CoSimulation,
                Logger::new(None, false),
            );
            instance.setup_experiment(None, 2.0, None).unwrap();
            instance.set_real(&[101], &[onset]).unwrap();
            instance.enter_initialization_mode().unwrap();
            instance.exit_initialization_mode().unwrap();
            instance
        };
        let drives = |instance: &fmi2::Instance<Generator>| {
            let mut values = [0.0; 2];
            instance.get_real(&[1, 2], &mut values).unwrap();
            values
        };
        let past = initialized(1.0);
        let [n1, n2] = drives(&past);
        assert!(
            (n1 - 44.1).abs() < 1e-12 && (n2 - 13.2).abs() < 1e-12,
            "{n1} {n2}"
        );
        let mut later = initialized(2.05);
        assert_eq!(drives(&later), [20.6, 20.6]);
        let mut t = 2.0;
        for _ in 0..50 {
            later.do_step(t, 1e-3).unwrap();
            t += 1e-3;
        }
        assert_eq!(drives(&later), [165.0, 0.5]);
    }

    #[test]
    fn the_fmu_state_holds_the_law_and_its_coefficients() {
        use fmi2::Model;
        let generator = Generator {
            command: SaccadeCommand {
                law: Law::Human,
                human: HumanCoefficients {
                    burst_max: 123.0,
                    ..HumanCoefficients::FITTED
                },
                ..SaccadeCommand::DEFAULT
            },
        };
        let mut out = StateWriter::default();
        generator.save(&mut out);
        let bytes = out.into_bytes();
        let loaded = Generator::load(&mut StateReader::new(&bytes)).unwrap();
        assert_eq!(loaded, generator);
        // a forged law value is refused: the law's i32 follows 4 + 1 + 1 values (41 bytes)
        let mut forged = bytes.clone();
        forged[41..45].copy_from_slice(&7i32.to_le_bytes());
        let error = Generator::load(&mut StateReader::new(&forged)).unwrap_err();
        assert!(error.contains("law = 7"), "{error}");
    }
}
