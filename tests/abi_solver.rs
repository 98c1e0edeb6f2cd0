//! The `solver` and `tolerance` parameters through the C ABI: rosenbrock against the independent
//! reference, the tolerance of fmi2SetupExperiment (the stricter wins), the FMU state carrying
//! the solver's step size, and a failed step ending in fmi2Discard with the state kept.

mod common;

use std::ptr;

use common::*;
use fmi_contract::fmi2Status;
use fmi_sys::fmi2::*;

/// The value reference of `name` in the FMI 2.0 modelDescription.xml.
fn vr(name: &str) -> u32 {
    fmu2().description.vr(name)
}

const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

const SOLVER: u32 = 121;
const TOLERANCE: u32 = 122;
const ROSENBROCK: i32 = 2;
const H: f64 = 1e-3;

fn set_integer(inst: &mut Instance<'static>, vr: u32, value: i32) -> fmi2Status {
    // SAFETY: live instance; one value reference and one value.
    unsafe { (fmu2().lib.set_integer)(inst.c, &vr, 1, &value) }
}

fn get_integer(inst: &Instance<'static>, vr: u32) -> i32 {
    let mut value = -1;
    // SAFETY: live instance; one value reference and one writable value.
    let status = unsafe { (fmu2().lib.get_integer)(inst.c, &vr, 1, &mut value) };
    assert_eq!(status, OK, "{}", inst.book().dump());
    value
}

/// An initialized instance with `solver` = rosenbrock, parameter `tolerance` (None: default) and
/// fmi2SetupExperiment's tolerance (None: undefined).
fn rosenbrock(name: &str, tolerance: Option<f64>, experiment: Option<f64>) -> Instance<'static> {
    let fmu = fmu2();
    let mut inst = fmu.instantiate_with(&fmi_contract::InstantiateArgs {
        logging_on: true,
        ..fmu.args(name)
    });
    // SAFETY: live instance.
    let status = unsafe {
        (fmu2().lib.setup_experiment)(
            inst.c,
            fmi2Boolean::from(experiment.is_some()),
            experiment.unwrap_or(0.0),
            0.0,
            0,
            0.0,
        )
    };
    assert_eq!(status, OK, "{}", inst.book().dump());
    assert_eq!(set_integer(&mut inst, SOLVER, ROSENBROCK), OK);
    if let Some(tolerance) = tolerance {
        assert_eq!(inst.set_reals(&[(TOLERANCE, tolerance)]), OK);
    }
    assert_eq!(inst.enter_init(), OK);
    // Only a tolerance below what double precision can meet gets a warning.
    let expected = if experiment.is_some_and(|t| t < 1e-12) {
        WARNING
    } else {
        OK
    };
    assert_eq!(
        inst.exit_initialization(),
        expected,
        "{}",
        inst.book().dump()
    );
    inst
}

/// Steps `ms` 1 ms steps of the 40 deg pulse-step from the FMU's time `from_ms`, returning θ
/// after each.
fn saccade(inst: &mut Instance<'static>, from_ms: u32, ms: u32) -> Vec<f64> {
    (from_ms..from_ms + ms)
        .map(|k| {
            let (n1, n2) = pulse_step(40.0, k);
            assert_eq!(inst.set_reals(&[(vr("N1"), n1), (vr("N2"), n2)]), OK);
            assert_eq!(inst.step(f64::from(k) * H, H), OK, "{}", inst.book().dump());
            inst.get1(vr("theta"))
        })
        .collect()
}

#[test]
fn rosenbrock_through_the_c_abi_matches_the_independent_reference() {
    // The `issue` scenario of tests/data/solver_reference.csv: rest, then pulse-steps to +10,
    // -20, +30, +40 deg (SciPy Radau at rtol 1e-12 on the Python equations).
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/solver_reference.csv"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| l.starts_with("issue,"))
        .map(|l| l.split(',').skip(2).map(|x| x.parse().unwrap()).collect())
        .collect();
    let mut inst = rosenbrock("rosenbrock-reference", None, None);
    assert_eq!(get_integer(&inst, SOLVER), ROSENBROCK);
    inst.book()
        .assert_logged(OK, &["solver rosenbrock", "tolerance 1e-6"]);
    let mut worst: f64 = 0.0;
    for (k, pair) in rows.windows(2).enumerate() {
        assert_eq!(
            inst.set_reals(&[(vr("N1"), pair[0][0]), (vr("N2"), pair[0][1])]),
            OK
        );
        assert_eq!(inst.step(k as f64 * H, H), OK);
        worst = worst.max((inst.get1(vr("theta")) - pair[1][2]).abs());
    }
    assert!(worst < 1e-6, "max theta error {worst:e} deg");
}

#[test]
fn the_stricter_of_parameter_and_setup_experiment_tolerance_wins() {
    let fmu = fmu2();
    let run = |name: &str, tolerance, experiment| {
        let mut inst = rosenbrock(name, tolerance, experiment);
        saccade(&mut inst, 0, 80)
    };
    let loose = run("loose", Some(1e-4), None);
    let tight = run("tight", Some(1e-8), None);
    assert_ne!(loose, tight);
    // A tighter experiment tolerance tightens a loose parameter ...
    assert_eq!(run("experiment-tightens", Some(1e-4), Some(1e-8)), tight);
    // ... and a looser one does not loosen a tight parameter.
    assert_eq!(run("experiment-looser", Some(1e-8), Some(1e-4)), tight);
    // What is in force is logged.
    let inst = rosenbrock("logged", Some(1e-4), Some(1e-8));
    inst.book().assert_logged(
        OK,
        &["tolerance 1e-8", "tolerance = 1e-4", "SetupExperiment"],
    );
    // A tolerance double precision cannot meet is raised to 1e-12, with a warning.
    let inst = rosenbrock("too-tight", None, Some(1e-20));
    inst.book()
        .assert_logged(WARNING, &["below 1e-12", "using 1e-12"]);
    // A non-positive defined tolerance is refused; an undefined one is ignored whatever its value.
    let mut bad = fmu.fresh("bad-tolerance");
    // SAFETY: live instance.
    let status = unsafe { (fmu2().lib.setup_experiment)(bad.c, 1, -1.0, 0.0, 0, 0.0) };
    assert_eq!(status, ERROR);
    bad.book()
        .assert_logged(ERROR, &["tolerance = -1", "positive"]);
    // SAFETY: live instance.
    let status = unsafe { (fmu2().lib.setup_experiment)(bad.c, 0, -1.0, 0.0, 0, 0.0) };
    assert_eq!(status, OK, "{}", bad.book().dump());
    assert_eq!(bad.enter_init(), OK);
}

#[test]
fn solver_and_tolerance_are_fixed_and_checked() {
    let fmu = fmu2();
    let mut inst = fmu.fresh("fixed");
    assert_eq!(set_integer(&mut inst, SOLVER, 3), ERROR);
    assert_eq!(inst.set_reals(&[(TOLERANCE, 0.5)]), ERROR);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(get_integer(&inst, SOLVER), 1, "rk4 is the default");
    assert_eq!(inst.exit_initialization(), OK);
    assert_eq!(set_integer(&mut inst, SOLVER, ROSENBROCK), ERROR);
    assert_eq!(inst.set_reals(&[(TOLERANCE, 1e-8)]), ERROR);
    assert_eq!(get_integer(&inst, SOLVER), 1);
}

fn get_state(inst: &Instance<'static>) -> fmi2FMUstate {
    let mut state: fmi2FMUstate = ptr::null_mut();
    // SAFETY: live instance; `state` is writable and NULL.
    assert_eq!(
        unsafe { (fmu2().lib.get_fmu_state)(inst.c, &mut state) },
        OK
    );
    state
}

fn serialize(inst: &Instance<'static>, state: fmi2FMUstate) -> Vec<u8> {
    let mut size = 0usize;
    // SAFETY: live instance and state; size is writable.
    assert_eq!(
        unsafe { (fmu2().lib.serialized_fmu_state_size)(inst.c, state, &mut size) },
        OK
    );
    let mut bytes = vec![0u8; size];
    // SAFETY: live instance and state; the buffer holds `size` bytes.
    let status = unsafe {
        (fmu2().lib.serialize_fmu_state)(inst.c, state, bytes.as_mut_ptr().cast::<fmi2Byte>(), size)
    };
    assert_eq!(status, OK);
    bytes
}

#[test]
fn a_restored_fmu_state_continues_bit_for_bit() {
    // Mid-saccade the carried step size matters: restoring the states alone would restart the
    // controller from the step size reached later, and the continuation would differ.
    let mut inst = rosenbrock("state", None, None);
    saccade(&mut inst, 0, 30);
    let mut state = get_state(&inst);
    let bytes = serialize(&inst, state);
    let original = saccade(&mut inst, 30, 40);
    // SAFETY: live instance and state.
    assert_eq!(unsafe { (fmu2().lib.set_fmu_state)(inst.c, state) }, OK);
    assert_eq!(saccade(&mut inst, 30, 40), original, "fmi2SetFMUstate");
    // SAFETY: live instance and state, freed once.
    assert_eq!(
        unsafe { (fmu2().lib.free_fmu_state)(inst.c, &mut state) },
        OK
    );
    // Into another instance that has run differently, through the serialized bytes.
    let mut other = rosenbrock("state-copy", None, None);
    saccade(&mut other, 0, 55);
    let mut copy: fmi2FMUstate = ptr::null_mut();
    // SAFETY: live instance; the buffer holds bytes.len() bytes; `copy` is writable.
    let status = unsafe {
        (fmu2().lib.de_serialize_fmu_state)(
            other.c,
            bytes.as_ptr().cast::<fmi2Byte>(),
            bytes.len(),
            &mut copy,
        )
    };
    assert_eq!(status, OK, "{}", other.book().dump());
    // SAFETY: live instance and state.
    assert_eq!(unsafe { (fmu2().lib.set_fmu_state)(other.c, copy) }, OK);
    assert_eq!(saccade(&mut other, 30, 40), original, "deserialized");
    // SAFETY: live instance and state, freed once.
    assert_eq!(
        unsafe { (fmu2().lib.free_fmu_state)(other.c, &mut copy) },
        OK
    );
}

#[test]
fn a_failed_rosenbrock_step_is_discarded_with_the_state_kept() {
    // The 40 deg pulse held for a whole 0.3 s communication step drives the eye past
    // theta_max = 90 deg: the same failure rule as rk4, fmi2Discard and nothing changed. (The
    // bound on step attempts ends in the same StepFailure path; the solver's unit tests reach
    // it, since no drive held over one step needs 10 000 attempts even at tolerance 1e-12.)
    let mut inst = rosenbrock("angle-limit", Some(1e-12), None);
    let (n1, n2) = pulse_step(40.0, 0);
    assert_eq!(inst.set_reals(&[(vr("N1"), n1), (vr("N2"), n2)]), OK);
    let before = inst.snapshot();
    assert_eq!(inst.step(0.0, 0.3), DISCARD, "{}", inst.book().dump());
    inst.book().assert_logged(
        DISCARD,
        &["beyond theta_max = 90 deg", "state at t = 0 s kept"],
    );
    assert_bits_eq(&inst.snapshot(), &before, "after the discarded step");
    let (status, last) = inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!((status, last), (OK, 0.0));
    // The master retries with a shorter step, which succeeds and continues the saccade.
    assert_eq!(inst.step(0.0, H), OK, "{}", inst.book().dump());
    assert!(inst.get1(vr("theta")) != before[0]);
}

#[test]
fn rk4_stays_the_default_and_ignores_the_tolerance() {
    let fmu = fmu2();
    let run = |name: &str, tolerance: Option<f64>| {
        let mut inst = fmu.fresh(name);
        assert_eq!(inst.setup(0.0, None), OK);
        if let Some(tolerance) = tolerance {
            assert_eq!(inst.set_reals(&[(TOLERANCE, tolerance)]), OK);
        }
        assert_eq!(inst.enter_init(), OK);
        assert_eq!(inst.exit_initialization(), OK);
        saccade(&mut inst, 0, 40)
    };
    let default = run("rk4-default", None);
    assert_eq!(run("rk4-tolerance", Some(1e-3)), default);
    // And it is the RK4 of the solver module, bit for bit.
    let parameters = eye::model::Parameters::ADOPTED;
    let mut state = parameters.primary_equilibrium();
    for (k, theta) in default.iter().enumerate() {
        let (n1, n2) = pulse_step(40.0, k as u32);
        let drives = eye::model::Drives {
            muscle1: n1,
            muscle2: n2,
        };
        state = eye::solver::integrate(&parameters, &state, &drives, 0.0, H, 1e-5, 90.0).unwrap();
        assert_eq!(state.theta.to_bits(), theta.to_bits(), "step {k}");
    }
}

#[test]
fn physics_abuse_with_rosenbrock_gives_ok_warning_or_discard_with_the_state_kept() {
    // tests/abi.rs's abuse cases for rk4, here with solver = rosenbrock.
    physics_abuse(|name| rosenbrock(name, None, None));
}
