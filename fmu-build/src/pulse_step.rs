//! The seed's pulse–step neural controller (docs/model.md §4.2), as piecewise-constant drives.

/// Primary-position drive N0, g (model.md table 4.1).
pub const PRIMARY_DRIVE: f64 = 20.6;

/// The pulse–step drives of a saccade of `amplitude` degrees (A = |amplitude| ≥ 0 towards
/// muscle 1) starting at `onset` seconds: each entry is `(start time s, N1 g, N2 g)`, held until
/// the next entry.
pub fn segments(amplitude: f64, onset: f64) -> Vec<(f64, f64, f64)> {
    let a = amplitude.abs();
    let agonist_pulse = 55.0 + 11.0 * a;
    let agonist_step = PRIMARY_DRIVE + 2.35 * a;
    let antagonist_pause = 0.5;
    let antagonist_step = PRIMARY_DRIVE - 0.74 * a;
    let pulse_width = (10.0 + a) * 1e-3;
    let pause_width = pulse_width + 6e-3;
    vec![
        (0.0, PRIMARY_DRIVE, PRIMARY_DRIVE),
        (onset, agonist_pulse, antagonist_pause),
        (onset + pulse_width, agonist_step, antagonist_pause),
        (onset + pause_width, agonist_step, antagonist_step),
    ]
}

/// The plant's activation time constants for this controller (model.md §5), s:
/// `(tau1_act, tau1_deact, tau2_act, tau2_deact)`; the agonist's rise is (11.7 − 0.2·A) ms.
pub fn time_constants(amplitude: f64) -> (f64, f64, f64, f64) {
    let a = amplitude.abs();
    ((11.7 - 0.2 * a) * 1e-3, 2.0e-3, 1.9e-3, 2.4e-3)
}

/// Rounds to 1e-9 (a nanosecond, a nanogram-force), so that sums such as 0.05 + 0.026 are written
/// as the intended 0.076 and not 0.07600000000000001: an importer that matches times exactly
/// would otherwise apply the switch one step late.
fn tidy(value: f64) -> f64 {
    (value * 1e9).round() / 1e9
}

/// An fmpy input file (`--input-file`) holding the drives piecewise constant until `stop`:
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

    #[test]
    fn ten_degree_values_match_the_seed_table() {
        let s = segments(10.0, 0.05);
        assert_eq!(s[1].1, 165.0);
        assert!((s[2].1 - 44.1).abs() < 1e-12);
        assert!((s[3].2 - 13.2).abs() < 1e-12);
        assert!((s[2].0 - 0.07).abs() < 1e-12);
        assert!((s[3].0 - 0.076).abs() < 1e-12);
        let (t1a, ..) = time_constants(10.0);
        assert!((t1a - 9.7e-3).abs() < 1e-15);
    }

    #[test]
    fn csv_repeats_each_switch_time() {
        let csv = input_csv(&segments(10.0, 0.05), 0.5);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + 1 + 2 * 3 + 1);
        assert_eq!(lines[2], "0.05,20.6,20.6");
        assert_eq!(lines[3], "0.05,165.0,0.5");
        assert_eq!(lines[6], "0.076,44.1,0.5");
        assert_eq!(lines[7], "0.076,44.1,13.2");
    }
}
