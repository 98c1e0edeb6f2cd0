//! Memory over long runs, measured once and reported (docs/tests.md), not part of the test
//! command: `cargo test --release --test soak -- --ignored --nocapture --test-threads=1`.
//!
//! - one hour of simulated time at 1 ms with saccade-like drives: the resident memory after
//!   the first minute stays within 1 MiB;
//! - 100,000 instance churns (instantiate, initialize, step, FMU states, some left unfreed,
//!   serialize, free): the resident memory after the first 5,000 stays within 1 MiB.

use fmi_contract::suite::resident_bytes;
use fmi_contract::{Fmu, Instance, fmi2Status_fmi2OK as OK, fmi2Type_fmi2CoSimulation};

fn eye() -> Fmu {
    Fmu::load(
        "eye",
        std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/modelDescription/eye.xml"
        )),
    )
}

/// The seed's pulse-step of `amplitude` deg (model.md §4.2) at `ms` milliseconds after its onset,
/// towards muscle 1 for a positive amplitude.
fn saccade(amplitude: f64, ms: u32) -> (f64, f64) {
    let a = amplitude.abs();
    let t = f64::from(ms);
    let agonist = if t < 10.0 + a {
        55.0 + 11.0 * a
    } else {
        20.6 + 2.35 * a
    };
    let antagonist = if t < 16.0 + a {
        0.5
    } else {
        (20.6 - 0.74 * a).max(0.0)
    };
    if amplitude >= 0.0 {
        (agonist, antagonist)
    } else {
        (antagonist, agonist)
    }
}

#[test]
#[ignore = "a one-hour soak: run it with --release --ignored (see the file's documentation)"]
fn one_simulated_hour_at_1_ms_keeps_the_resident_memory_flat() {
    let fmu = eye();
    let mut i = fmu.initialized("soak", &[]);
    let vr = |n: &str| fmu.description.variable(n).value_reference;
    let (n1, n2, theta) = (vr("N1"), vr("N2"), vr("theta"));
    let mut t = 0.0;
    let mut baseline = 0;
    // Each second a 10 deg saccade, alternating in direction, so the eye stays near the middle.
    for ms in 0..3_600_000u32 {
        let second = ms / 1000;
        let amplitude = if second.is_multiple_of(2) {
            10.0
        } else {
            -10.0
        };
        let (a, b) = saccade(amplitude, ms % 1000);
        assert_eq!(i.set_real(n1, a), OK);
        assert_eq!(i.set_real(n2, b), OK);
        assert_eq!(i.do_step(t, 1e-3), OK, "{}", i.log.dump());
        t += 1e-3;
        if ms == 60_000 {
            baseline = resident_bytes();
        }
        if ms.is_multiple_of(600_000) {
            let (_, x) = i.get_reals(&[theta]);
            println!(
                "t = {:>6.0} s: RSS {} bytes, theta {:.3} deg",
                t,
                resident_bytes(),
                x[0]
            );
        }
    }
    let end = resident_bytes();
    println!("after 3,600,000 steps: RSS {end} bytes (at 60 s: {baseline})");
    assert!(
        end <= baseline + (1 << 20),
        "RSS grew from {baseline} to {end} bytes"
    );
}

#[test]
#[ignore = "100,000 instance churns: run it with --release --ignored"]
fn one_hundred_thousand_instance_churns_keep_the_resident_memory_flat() {
    let fmu = eye();
    let churn = |k: u32| {
        let mut i: Instance<'_> = fmu.instance("churn", fmi2Type_fmi2CoSimulation);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        assert_eq!(i.exit_init(), OK);
        for step in 0..3 {
            assert_eq!(i.do_step(f64::from(step) * 1e-3, 1e-3), OK);
        }
        let (_, mut kept) = i.get_state();
        let (_, _left_to_free_instance) = i.get_state();
        let bytes = i.serialize(kept);
        let (_, mut copy) = i.deserialize(&bytes);
        if k.is_multiple_of(2) {
            assert_eq!(i.free_state(&mut kept), OK);
            assert_eq!(i.free_state(&mut copy), OK);
        }
    };
    for k in 0..5_000 {
        churn(k);
    }
    let baseline = resident_bytes();
    for k in 5_000..100_000 {
        churn(k);
        if k.is_multiple_of(20_000) {
            println!("{k} churns: RSS {} bytes", resident_bytes());
        }
    }
    let end = resident_bytes();
    println!("after 100,000 churns: RSS {end} bytes (after 5,000: {baseline})");
    assert!(
        end <= baseline + (1 << 20),
        "RSS grew from {baseline} to {end} bytes"
    );
}
