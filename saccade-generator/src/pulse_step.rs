//! The pulse–step neural controller: the seed's law (docs/model.md §4.2), with the two optional
//! changes this FMU offers (a cap on the agonist pulse height, pulse-width modulation, model.md §6;
//! a floor on the antagonist step), and a human law fitted to the human main sequence
//! ([`Law::Human`], docs/human-saccades.md). Pure, safe Rust: no FMI, no I/O.
//!
//! The seed's law, for a saccade of amplitude `A` degrees (`a = |A|`), starting at `onset`:
//!
//! | quantity | law | unit |
//! |---|---|---|
//! | agonist pulse height | 55 + 11·a | gf |
//! | agonist step | N0 + 2.35·a | gf |
//! | antagonist pause | 0.5 | gf |
//! | antagonist step | N0 − 0.74·a | gf |
//! | agonist pulse width T1 | 10 + a | ms |
//! | antagonist pause T2 | T1 + 6 | ms |
//!
//! The agonist pulse and the antagonist pause both start at the onset. For `A ≥ 0` muscle 1 is
//! the agonist; for `A < 0` the muscles' roles swap (model.md §5).

/// Primary-position drive N0 of the plant, gf (model.md table 4.1).
pub const PRIMARY_DRIVE: f64 = 20.6;

/// Antagonist drive during its pause, gf.
pub const ANTAGONIST_PAUSE_DRIVE: f64 = 0.5;

/// How much longer the antagonist pause lasts than the agonist pulse, s.
pub const PAUSE_EXTENSION: f64 = 6e-3;

/// Switch times are applied this much early, s, so that a communication point that misses a
/// switch time by floating-point round-off (0.05 + 0.026 = 0.07600000000000001) still sees it.
pub const SWITCH_TOLERANCE: f64 = 1e-9;

/// Which pulse–step law codes the amplitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// The seed's law (model.md §4.2): pulse 55 + 11·a gf for (10 + a) ms, agonist rise
    /// (11.7 − 0.2·a) ms. Reproduces the paper's figures; too fast above 15 deg for a human.
    Seed,
    /// The human law of [`HumanCoefficients`]: a saturating burst, a width that grows with the
    /// amplitude, a step that holds the eye on target.
    Human,
}

impl Law {
    /// Every law in the order of the FMU's enumeration items (value 1, 2, ...).
    pub const ALL: [Law; 2] = [Law::Seed, Law::Human];

    /// The enumeration value of the FMU variable `law` (1 = seed, 2 = human).
    pub fn value(self) -> i32 {
        match self {
            Law::Seed => 1,
            Law::Human => 2,
        }
    }

    /// The law of an enumeration value; the FMI layer passes only 1..=2, anything else is the
    /// seed's law.
    pub fn from_value(value: i32) -> Law {
        if value == 2 { Law::Human } else { Law::Seed }
    }
}

/// The static gain of the nominal plant that the human law's step inverts: the step
/// difference N_ag − N_an (gf) per degree of eye position that holds the eye at the target.
/// From the plant's statics (model.md §2, table 4.1) with the antagonist step of
/// [`human_step`]: the gain that holds the eye exactly on target is 3.183–3.195 gf/deg over
/// 1–50 deg, so 3.19 holds it within 0.22 % (the seed's 3.09 holds it about 3 % short).
pub const HUMAN_STEP_GAIN: f64 = 3.19;

/// The agonist's share of the step difference at small amplitudes (the seed's 2.35 / 3.09):
/// motoneurons of the agonist gain rate with eye position faster than the antagonist's lose it.
pub const AGONIST_STEP_SHARE: f64 = 2.35 / 3.09;

/// Agonist activation time constant of the human law, s: constant, so that the activation
/// dynamics of the muscle do not depend on the amplitude asked for (the seed's (11.7 − 0.2·a)
/// ms does); 12 ms gives the human skewness of about 0.45 from 3 to 10 deg (1 deg saccades
/// peak early, 0.28: docs/human-saccades.md).
pub const HUMAN_AGONIST_ACTIVATION: f64 = 12e-3;

/// The coefficients of the human law, fitted through the FMUs to the human main sequence
/// (docs/human-saccades.md; refit them with `oculomotor-fmu fit --main-sequence FILE.csv`).
///
/// With `a = |A|`, the burst's saturation `S(a) = 1 − exp(−a / burst_saturation)` and the
/// width's build-up `W(a) = 1 − exp(−a / width_build_saturation)`:
///
/// | quantity | law | unit |
/// |---|---|---|
/// | agonist pulse height | N0 + burst_max · S(a) | gf |
/// | agonist pulse width T1 | width_build · W(a) + width_slope · a + width_curvature · a² | s |
/// | antagonist pause | 0.5 gf for T1 + 6 ms · S(a) | |
/// | antagonist step | N0 · exp(−0.2395 · 3.19 · a / N0) ([`human_step`]) | gf |
/// | agonist step | antagonist step + 3.19 · a | gf |
///
/// The pulse height saturates with the amplitude as the burst neurons' firing rate does; the
/// width grows with the amplitude: it builds up over the first degrees (a pulse must last about
/// an activation time constant to move the eye at all), then grows linearly, and faster for
/// the largest saccades, whose saturated pulse must push for longer against the orbit's
/// growing elastic load. The antagonist's pause outlasts the pulse by the seed's 6 ms only as
/// the burst saturates: a full 6 ms after a 2 ms pulse would by itself throw a 1 deg saccade
/// 30 % beyond its target. The step holds the eye on target ([`HUMAN_STEP_GAIN`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HumanCoefficients {
    /// Height of the pulse above the rest drive once the burst has saturated, gf.
    pub burst_max: f64,
    /// Amplitude over which the burst saturates (to 1 − 1/e of `burst_max`), deg.
    pub burst_saturation: f64,
    /// Part of the pulse width that builds up over the first degrees, s.
    pub width_build: f64,
    /// Amplitude over which that part builds up (to 1 − 1/e), deg.
    pub width_build_saturation: f64,
    /// Growth of the pulse width with the amplitude, s/deg.
    pub width_slope: f64,
    /// Quadratic growth of the pulse width with the amplitude, s/deg².
    pub width_curvature: f64,
}

impl HumanCoefficients {
    /// The shipped coefficients: the fit of docs/human-saccades.md to the human data of
    /// `human_main_sequence.csv` shipped with the Python package.
    pub const FITTED: HumanCoefficients = HumanCoefficients {
        burst_max: 371.38,
        burst_saturation: 48.193,
        width_build: 20.073e-3,
        width_build_saturation: 3.0685,
        width_slope: 1.5533e-3,
        width_curvature: 8.3157e-6,
    };

    /// The burst's saturation `S(a)` at `a = |A|` deg, in 0..1.
    pub fn saturation(&self, a: f64) -> f64 {
        -(-a / self.burst_saturation).exp_m1()
    }

    /// The agonist pulse width T1 at `a = |A|` deg, s.
    pub fn width(&self, a: f64) -> f64 {
        let build = -(-a / self.width_build_saturation).exp_m1();
        self.width_build * build + (self.width_slope + self.width_curvature * a) * a
    }
}

/// What the controller is asked for (the generator's parameters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaccadeCommand {
    /// Signed amplitude, deg: positive towards muscle 1, negative towards muscle 2.
    pub amplitude: f64,
    /// Start of the pulse and of the pause, s.
    pub onset: f64,
    /// Agonist pulse width, s; `0` means the seed's law (10 + |A|) ms.
    pub pulse_width: f64,
    /// Cap on the agonist pulse height, gf; `0` means no cap (the seed's law). A pulse that would
    /// be higher is held at the cap with the seed's width, so that above the cap the amplitude
    /// is coded by the pulse width alone (pulse-width modulation, model.md §6).
    pub pulse_max: f64,
    /// Whether the antagonist step is floored at 0 gf, the deficit being added to the agonist
    /// step so that the step difference N1s − N2s keeps the seed's 3.09·|A| gf (the seed's law
    /// makes the antagonist step negative above 27.8 deg).
    pub antagonist_floor: bool,
    /// Drive of both muscles at rest, gf (the plant's `N0`).
    pub primary_drive: f64,
    /// Which law codes the amplitude.
    pub law: Law,
    /// The coefficients of [`Law::Human`] (unused by the seed's law).
    pub human: HumanCoefficients,
}

impl SaccadeCommand {
    /// The seed's 10 deg saccade at 50 ms with every option off.
    pub const DEFAULT: SaccadeCommand = SaccadeCommand {
        amplitude: 10.0,
        onset: 0.05,
        pulse_width: 0.0,
        pulse_max: 0.0,
        antagonist_floor: false,
        primary_drive: PRIMARY_DRIVE,
        law: Law::Seed,
        human: HumanCoefficients::FITTED,
    };

    /// The plant's time constants that go with this saccade (model.md §5).
    pub fn plant_time_constants(&self) -> PlantTimeConstants {
        match self.law {
            Law::Seed => plant_time_constants(self.amplitude),
            Law::Human => assign_time_constants(
                self.amplitude,
                (HUMAN_AGONIST_ACTIVATION, AGONIST_DEACTIVATION),
            ),
        }
    }
}

/// Agonist deactivation time constant, s (the seed's t1d, both laws).
pub const AGONIST_DEACTIVATION: f64 = 2.0e-3;

/// Antagonist (activation, deactivation) time constants, s (the seed's, both laws).
pub const ANTAGONIST_TIME_CONSTANTS: (f64, f64) = (1.9e-3, 2.4e-3);

/// The plant's activation time constants that go with a saccade (model.md §5), s, named after
/// the plant's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantTimeConstants {
    /// Muscle 1 activation (drive above activation).
    pub tau1_act: f64,
    /// Muscle 1 deactivation.
    pub tau1_deact: f64,
    /// Muscle 2 activation.
    pub tau2_act: f64,
    /// Muscle 2 deactivation.
    pub tau2_deact: f64,
}

/// The pulse–step of one saccade, in agonist/antagonist terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulseStep {
    /// Whether muscle 1 is the agonist (amplitude ≥ 0).
    pub towards_muscle1: bool,
    /// Drive of both muscles before the onset, gf.
    pub rest: f64,
    /// Start of pulse and pause, s.
    pub onset: f64,
    /// Agonist pulse height, gf.
    pub agonist_pulse: f64,
    /// Agonist pulse width T1, s.
    pub pulse_duration: f64,
    /// Agonist drive after the pulse, gf.
    pub agonist_step: f64,
    /// Antagonist drive during its pause, gf.
    pub antagonist_pause: f64,
    /// Antagonist pause T2 = T1 + 6 ms, s (human law: T1 + 6 ms · S(a)).
    pub pause_duration: f64,
    /// Antagonist drive after the pause, gf (negative above 27.8 deg without the floor).
    pub antagonist_step: f64,
}

impl PulseStep {
    /// The pulse–step for `command` (model.md §4.2 and the options of [`SaccadeCommand`]).
    /// `antagonist_floor` is the seed law's option (the human law's antagonist step is never
    /// negative); the cap and an explicit width apply to both laws.
    pub fn new(command: &SaccadeCommand) -> PulseStep {
        let a = command.amplitude.abs();
        let n0 = command.primary_drive;
        let (agonist_step, antagonist_step) = match command.law {
            Law::Seed => {
                let (mut agonist, mut antagonist) = (n0 + 2.35 * a, n0 - 0.74 * a);
                if command.antagonist_floor && antagonist < 0.0 {
                    agonist -= antagonist;
                    antagonist = 0.0;
                }
                (agonist, antagonist)
            }
            Law::Human => human_step(a, n0),
        };
        let (law_height, law_width, pause_extension) = match command.law {
            Law::Seed => (55.0 + 11.0 * a, (10.0 + a) * 1e-3, PAUSE_EXTENSION),
            Law::Human => {
                let h = &command.human;
                let s = h.saturation(a);
                (n0 + h.burst_max * s, h.width(a), PAUSE_EXTENSION * s)
            }
        };
        let agonist_pulse = if command.pulse_max > 0.0 {
            law_height.min(command.pulse_max)
        } else {
            law_height
        };
        let pulse_duration = if command.pulse_width > 0.0 {
            command.pulse_width
        } else {
            law_width
        };
        PulseStep {
            towards_muscle1: command.amplitude >= 0.0,
            rest: n0,
            onset: command.onset,
            agonist_pulse,
            pulse_duration,
            agonist_step,
            antagonist_pause: ANTAGONIST_PAUSE_DRIVE,
            pause_duration: pulse_duration + pause_extension,
            antagonist_step,
        }
    }

    /// The agonist and antagonist drives at time `t`, gf: right-continuous, i.e. at a switch
    /// time (within [`SWITCH_TOLERANCE`]) the new value.
    pub fn agonist_antagonist_at(&self, t: f64) -> (f64, f64) {
        let reached = |switch: f64| t >= switch - SWITCH_TOLERANCE;
        let agonist = if !reached(self.onset) {
            self.rest
        } else if !reached(self.onset + self.pulse_duration) {
            self.agonist_pulse
        } else {
            self.agonist_step
        };
        let antagonist = if !reached(self.onset) {
            self.rest
        } else if !reached(self.onset + self.pause_duration) {
            self.antagonist_pause
        } else {
            self.antagonist_step
        };
        (agonist, antagonist)
    }

    /// The plant's drives `(N1, N2)` at time `t`, gf.
    pub fn drives_at(&self, t: f64) -> (f64, f64) {
        self.assign_muscles(self.agonist_antagonist_at(t))
    }

    fn assign_muscles(&self, (agonist, antagonist): (f64, f64)) -> (f64, f64) {
        if self.towards_muscle1 {
            (agonist, antagonist)
        } else {
            (antagonist, agonist)
        }
    }

    /// The drives as piecewise-constant segments: `(start time s, N1 gf, N2 gf)`, each held
    /// until the next one starts.
    pub fn segments(&self) -> Vec<(f64, f64, f64)> {
        let switches = [
            0.0,
            self.onset,
            self.onset + self.pulse_duration,
            self.onset + self.pause_duration,
        ];
        switches
            .into_iter()
            .map(|time| {
                let (n1, n2) = self.drives_at(time);
                (time, n1, n2)
            })
            .collect()
    }
}

/// The plant's time constants for a saccade of `amplitude` deg (model.md §5): the agonist rises
/// with (11.7 − 0.2·|A|) ms and falls with 2.0 ms, the antagonist rises with 1.9 ms and falls
/// with 2.4 ms; for a negative amplitude muscle 2 is the agonist.
pub fn plant_time_constants(amplitude: f64) -> PlantTimeConstants {
    let a = amplitude.abs();
    assign_time_constants(amplitude, ((11.7 - 0.2 * a) * 1e-3, AGONIST_DEACTIVATION))
}

/// The human law's step `(agonist, antagonist)` for `a = |A|` deg from the rest drive `n0`, gf:
/// the antagonist's rate falls from `n0` with the seed's initial slope 0.2395 · 3.19 gf/deg and
/// fades smoothly towards 0 (`n0 · exp(−0.2395 · 3.19 · a / n0)`: never negative, no kink),
/// and the agonist's is `HUMAN_STEP_GAIN · a` above it.
pub fn human_step(a: f64, n0: f64) -> (f64, f64) {
    let slope = (1.0 - AGONIST_STEP_SHARE) * HUMAN_STEP_GAIN;
    let antagonist = if n0 > 0.0 {
        n0 * (-slope * a / n0).exp()
    } else {
        0.0
    };
    (antagonist + HUMAN_STEP_GAIN * a, antagonist)
}

/// The agonist's (activation, deactivation) on the agonist of a saccade of `amplitude` deg, the
/// antagonist's on the other muscle.
fn assign_time_constants(amplitude: f64, agonist: (f64, f64)) -> PlantTimeConstants {
    let antagonist = ANTAGONIST_TIME_CONSTANTS;
    let ((tau1_act, tau1_deact), (tau2_act, tau2_deact)) = if amplitude >= 0.0 {
        (agonist, antagonist)
    } else {
        (antagonist, agonist)
    };
    PlantTimeConstants {
        tau1_act,
        tau1_deact,
        tau2_act,
        tau2_deact,
    }
}

/// Rounds to 1e-9 (a nanosecond, a nanogram-force), so that sums such as 0.05 + 0.026 are
/// written as the intended 0.076 and not 0.07600000000000001: an importer that matches times
/// exactly would otherwise apply the switch one step late.
fn tidy(value: f64) -> f64 {
    (value * 1e9).round() / 1e9
}

/// An fmpy input file (`--input-file`) holding the drives piecewise constant until `stop` s:
/// each switch is written as two rows at the same time (old value, then new value), which fmpy
/// reads as a discontinuity and applies the new value from the switch time on.
pub fn input_csv(segments: &[(f64, f64, f64)], stop: f64) -> String {
    let mut csv = String::from("\"time\",\"N1\",\"N2\"\n");
    let mut previous: Option<(f64, f64)> = None;
    for &(time, n1, n2) in segments {
        let (time, n1, n2) = (tidy(time), tidy(n1), tidy(n2));
        if let Some((p1, p2)) = previous {
            csv.push_str(&format!("{time:?},{p1:?},{p2:?}\n"));
        }
        csv.push_str(&format!("{time:?},{n1:?},{n2:?}\n"));
        previous = Some((n1, n2));
    }
    if let Some((n1, n2)) = previous {
        csv.push_str(&format!("{stop:?},{n1:?},{n2:?}\n"));
    }
    csv
}

#[cfg(test)]
mod tests {
    use super::*;

    fn command(amplitude: f64) -> SaccadeCommand {
        SaccadeCommand {
            amplitude,
            ..SaccadeCommand::DEFAULT
        }
    }

    #[test]
    fn ten_degree_values_match_the_seed_table() {
        let s = PulseStep::new(&command(10.0)).segments();
        assert_eq!(s[0], (0.0, 20.6, 20.6));
        assert_eq!(s[1].1, 165.0);
        assert_eq!(s[1].2, 0.5);
        assert!((s[2].1 - 44.1).abs() < 1e-12);
        assert!((s[3].2 - 13.2).abs() < 1e-12);
        assert!((s[2].0 - 0.07).abs() < 1e-12);
        assert!((s[3].0 - 0.076).abs() < 1e-12);
        let taus = plant_time_constants(10.0);
        assert!((taus.tau1_act - 9.7e-3).abs() < 1e-15);
        assert_eq!(taus.tau2_deact, 2.4e-3);
    }

    #[test]
    fn thirty_degrees_matches_the_seed_table() {
        let p = PulseStep::new(&command(30.0));
        assert!((p.agonist_pulse - 385.0).abs() < 1e-12);
        assert!((p.agonist_step - 91.1).abs() < 1e-12);
        assert!((p.antagonist_step + 1.6).abs() < 1e-12);
        assert!((p.pulse_duration - 0.040).abs() < 1e-15);
        assert!((p.pause_duration - 0.046).abs() < 1e-15);
        assert!((plant_time_constants(30.0).tau1_act - 5.7e-3).abs() < 1e-15);
    }

    #[test]
    fn negative_amplitude_swaps_the_muscles() {
        let plus = PulseStep::new(&command(12.0));
        let minus = PulseStep::new(&command(-12.0));
        for t in [0.0, 0.05, 0.06, 0.071, 0.077, 0.3] {
            let (a1, a2) = plus.drives_at(t);
            assert_eq!(minus.drives_at(t), (a2, a1), "t = {t}");
        }
        let (p, m) = (plant_time_constants(12.0), plant_time_constants(-12.0));
        assert_eq!((m.tau1_act, m.tau1_deact), (p.tau2_act, p.tau2_deact));
        assert_eq!((m.tau2_act, m.tau2_deact), (p.tau1_act, p.tau1_deact));
    }

    #[test]
    fn switches_are_right_continuous_and_tolerate_round_off() {
        let p = PulseStep::new(&command(10.0));
        assert_eq!(p.drives_at(0.05 - 1e-6), (20.6, 20.6));
        assert_eq!(p.drives_at(0.05), (165.0, 0.5));
        assert_eq!(p.drives_at(0.07 - 1e-6).0, 165.0);
        assert!((p.drives_at(0.05 + 0.02).0 - 44.1).abs() < 1e-12);
        assert_eq!(p.drives_at(0.076 - 1e-6).1, 0.5);
        assert!((p.drives_at(0.05 + 0.026).1 - 13.2).abs() < 1e-12);
    }

    #[test]
    fn explicit_pulse_width_replaces_the_seed_width() {
        let p = PulseStep::new(&SaccadeCommand {
            pulse_width: 0.014,
            ..command(10.0)
        });
        assert_eq!(p.pulse_duration, 0.014);
        assert!((p.pause_duration - 0.020).abs() < 1e-15);
        assert_eq!(p.agonist_pulse, 165.0);
    }

    #[test]
    fn cap_holds_the_height_and_keeps_the_width() {
        let seed = PulseStep::new(&command(30.0));
        let capped = PulseStep::new(&SaccadeCommand {
            pulse_max: 250.0,
            ..command(30.0)
        });
        assert_eq!(capped.agonist_pulse, 250.0);
        assert_eq!(capped.pulse_duration, seed.pulse_duration);
        assert_eq!(capped.pause_duration, seed.pause_duration);
        assert_eq!(capped.agonist_step, seed.agonist_step);
        // below the cap nothing changes
        let small = SaccadeCommand {
            pulse_max: 250.0,
            ..command(10.0)
        };
        assert_eq!(PulseStep::new(&small), PulseStep::new(&command(10.0)));
    }

    #[test]
    fn antagonist_floor_keeps_the_step_difference() {
        let seed = PulseStep::new(&command(40.0));
        let floored = PulseStep::new(&SaccadeCommand {
            antagonist_floor: true,
            ..command(40.0)
        });
        assert!(seed.antagonist_step < 0.0);
        assert_eq!(floored.antagonist_step, 0.0);
        let difference = |p: &PulseStep| p.agonist_step - p.antagonist_step;
        assert!((difference(&floored) - difference(&seed)).abs() < 1e-12);
        // below 27.8 deg the floor changes nothing
        let small = SaccadeCommand {
            antagonist_floor: true,
            ..command(27.0)
        };
        assert_eq!(PulseStep::new(&small), PulseStep::new(&command(27.0)));
    }

    #[test]
    fn csv_repeats_each_switch_time() {
        let csv = input_csv(&PulseStep::new(&command(10.0)).segments(), 0.5);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + 1 + 2 * 3 + 1);
        assert_eq!(lines[2], "0.05,20.6,20.6");
        assert_eq!(lines[3], "0.05,165.0,0.5");
        assert_eq!(lines[6], "0.076,44.1,0.5");
        assert_eq!(lines[7], "0.076,44.1,13.2");
        assert_eq!(lines[8], "0.5,44.1,13.2");
    }

    fn human(amplitude: f64) -> SaccadeCommand {
        SaccadeCommand {
            law: Law::Human,
            ..command(amplitude)
        }
    }

    #[test]
    fn human_step_holds_the_plants_static_gain_and_the_antagonist_fades() {
        let mut previous = 20.6;
        for a in [1.0, 5.0, 10.0, 20.0, 27.0, 40.0, 50.0] {
            let p = PulseStep::new(&human(a));
            let difference = p.agonist_step - p.antagonist_step;
            assert!((difference - 3.19 * a).abs() < 1e-12, "{a}: {difference}");
            assert!(
                p.antagonist_step > 0.0 && p.antagonist_step < previous,
                "{a}"
            );
            previous = p.antagonist_step;
        }
        // the seed's slope at small amplitudes: 20.6 - 0.764 a to first order
        let p = PulseStep::new(&human(0.01));
        assert!((p.antagonist_step - (20.6 - 0.01 * 3.19 * (1.0 - 2.35 / 3.09))).abs() < 1e-5);
        // 20.6 exp(-0.76395 · 40 / 20.6) = 4.6734 gf
        let p = PulseStep::new(&human(40.0));
        assert!(
            (p.antagonist_step - 4.6734).abs() < 1e-4,
            "{}",
            p.antagonist_step
        );
        // no rest drive, no antagonist step (and no division by zero)
        assert_eq!(human_step(10.0, 0.0), (31.9, 0.0));
    }

    #[test]
    fn human_pulse_follows_its_coefficients() {
        let h = HumanCoefficients::FITTED;
        for a in [2.0, 10.0, 30.0] {
            let p = PulseStep::new(&human(a));
            let s = 1.0 - (-a / h.burst_saturation).exp();
            let height = 20.6 + h.burst_max * s;
            assert!((p.agonist_pulse - height).abs() < 1e-9, "{a}");
            let build = 1.0 - (-a / h.width_build_saturation).exp();
            let width = h.width_build * build + h.width_slope * a + h.width_curvature * a * a;
            assert!((p.pulse_duration - width).abs() < 1e-15, "{a}");
            assert!((p.pause_duration - width - 6e-3 * s).abs() < 1e-15, "{a}");
            assert_eq!(p.antagonist_pause, 0.5);
        }
    }

    #[test]
    fn human_pulse_saturates_and_width_grows() {
        let p = |a: f64| PulseStep::new(&human(a));
        let mut previous = (20.6, 0.0, f64::INFINITY);
        for k in 1..=50 {
            let a = k as f64;
            let (height, width) = (p(a).agonist_pulse, p(a).pulse_duration);
            let rise = height - previous.0;
            assert!(height > p(a).agonist_step, "{a} deg: no pulse");
            assert!(
                rise > 0.0 && width > previous.1,
                "{a} deg: {height} gf, {width} s"
            );
            // smooth, no kink where the antagonist step reaches 0: ever more slowly
            assert!(rise < previous.2, "{a} deg: the pulse rose by {rise} gf");
            previous = (height, width, rise);
        }
        // a vanishing saccade has a vanishing pulse
        let tiny = p(1e-9);
        assert!((tiny.agonist_pulse - 20.6).abs() < 1e-6 && tiny.pulse_duration < 1e-9);
    }

    #[test]
    fn human_law_mirrors_and_has_constant_time_constants() {
        for a in [5.0, 30.0] {
            let (plus, minus) = (PulseStep::new(&human(a)), PulseStep::new(&human(-a)));
            for t in [0.0, 0.05, 0.06, 0.09, 0.2] {
                let (n1, n2) = plus.drives_at(t);
                assert_eq!(minus.drives_at(t), (n2, n1), "{a} deg, t = {t}");
            }
            let (p, m) = (
                human(a).plant_time_constants(),
                human(-a).plant_time_constants(),
            );
            assert_eq!(
                (p.tau1_act, p.tau1_deact, p.tau2_act, p.tau2_deact),
                (12e-3, 2.0e-3, 1.9e-3, 2.4e-3)
            );
            assert_eq!((m.tau1_act, m.tau1_deact), (p.tau2_act, p.tau2_deact));
            assert_eq!((m.tau2_act, m.tau2_deact), (p.tau1_act, p.tau1_deact));
        }
    }

    #[test]
    fn options_apply_to_the_human_law() {
        let capped = PulseStep::new(&SaccadeCommand {
            pulse_max: 150.0,
            ..human(40.0)
        });
        assert_eq!(capped.agonist_pulse, 150.0);
        let wide = PulseStep::new(&SaccadeCommand {
            pulse_width: 0.03,
            ..human(10.0)
        });
        assert_eq!(wide.pulse_duration, 0.03);
        // the seed's law is untouched by the human coefficients
        let odd = SaccadeCommand {
            human: HumanCoefficients {
                burst_max: 1.0,
                ..HumanCoefficients::FITTED
            },
            ..command(10.0)
        };
        assert_eq!(PulseStep::new(&odd), PulseStep::new(&command(10.0)));
    }
}
