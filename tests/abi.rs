//! Integration tests of the FMU through its C ABI: `libeye.so` is loaded with dlopen and every
//! call goes through the exported fmi2* symbols, as an FMI 2.0 co-simulation master does.

mod common;

use std::ffi::CStr;
use std::ptr;

use common::*;

const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// T0 of model.md §2 for the adopted parameters, g.
const T0: f64 = 14.726_013_8;
/// N0, g.
const N0: f64 = 20.6;

/// The 10 deg pulse-step of model.md §4.2 over the 1 ms step starting at `ms`.
fn ten_degree_drive(ms: u32) -> (f64, f64) {
    (
        if ms < 20 { 165.0 } else { 44.1 },
        if ms < 26 { 0.5 } else { 13.2 },
    )
}

fn start_value(vr: u32) -> Option<f64> {
    eye::variables::VARIABLES
        .iter()
        .find(|v| v.value_reference == vr)
        .map(real_start)
        .expect("known vr")
}

#[test]
fn library_is_the_shared_object() {
    let api = api();
    let mut info: libc::Dl_info = unsafe { std::mem::zeroed() };
    // SAFETY: the address is a function of the loaded library; info is writable.
    let found = unsafe { libc::dladdr(api.instantiate as *const libc::c_void, &mut info) };
    assert_ne!(found, 0);
    // SAFETY: dladdr filled dli_fname with a NUL-terminated path.
    let file = unsafe { CStr::from_ptr(info.dli_fname) }.to_string_lossy();
    assert!(
        file.ends_with("libeye.so"),
        "fmi2Instantiate resolved in {file}, not in libeye.so"
    );
}

/// Test 1: the whole life cycle of one instance, with a 10 deg saccade.
#[test]
fn whole_call_sequence() {
    let api = api();
    // SAFETY: both return static strings.
    let platform = unsafe { CStr::from_ptr((api.get_types_platform)()) };
    let version = unsafe { CStr::from_ptr((api.get_version)()) };
    assert_eq!(platform.to_str().unwrap(), "default");
    assert_eq!(version.to_str().unwrap(), "2.0");

    let mut inst = Instance::new("sequence", false);
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    // A fixed parameter (no effect on a 10 deg saccade) and both inputs, before initialization.
    assert_eq!(
        inst.set(&[(vr::THETA_MAX, 45.0), (vr::N1, N0), (vr::N2, N0)]),
        OK
    );
    assert_eq!(inst.enter_init(), OK);

    let all = all_value_references();
    let values = inst.get(&all);
    assert!(values.iter().all(|v| *v != UNWRITTEN));
    let value = |vr: u32| values[all.iter().position(|x| *x == vr).unwrap()];
    assert_eq!(value(vr::THETA), 0.0);
    assert_eq!(value(vr::THETA_DOT), 0.0);
    assert!((value(vr::F_T1) - T0).abs() < 1e-7, "{}", value(vr::F_T1));
    assert_eq!(value(vr::F_T1), value(vr::F_T2));
    assert_eq!(value(vr::T0), value(vr::F_T1));
    assert_eq!(value(vr::A1), N0);
    assert_eq!(value(vr::A2), N0);
    assert_eq!(value(vr::S1), 5.6);
    assert_eq!(value(vr::S2), -5.6);
    assert_eq!(value(vr::S1_DOT), 0.0);
    assert_eq!(value(vr::S2_DOT), 0.0);
    assert_eq!(value(vr::THETA_MAX), 45.0);
    for v in &eye::variables::VARIABLES {
        if let Some(start) = real_start(v)
            && v.value_reference != vr::THETA_MAX
        {
            assert_eq!(value(v.value_reference), start, "start value of {}", v.name);
        }
    }

    assert_eq!(inst.exit_init(), OK);
    let h = 1e-3;
    let mut t = 0.0;
    let mut peak: f64 = 0.0;
    for ms in 0..500 {
        let (n1, n2) = ten_degree_drive(ms);
        assert_eq!(inst.set(&[(vr::N1, n1), (vr::N2, n2)]), OK);
        assert_eq!(inst.do_step(t, h), OK, "step at {t}; {}", inst.log.dump());
        t += h;
        let out = inst.get(&[vr::THETA, vr::THETA_DOT]);
        assert!(out.iter().all(|v| v.is_finite()));
        peak = peak.max(out[1]);
    }
    let theta = inst.get1(vr::THETA);
    assert!((395.0..=410.0).contains(&peak), "peak velocity {peak}");
    assert!((9.5..=9.75).contains(&theta), "theta(0.5 s) = {theta}");

    let (status, last) = inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!(status, OK);
    assert_eq!(
        last.to_bits(),
        t.to_bits(),
        "last successful time {last} vs {t}"
    );
    let (status, terminated) = inst.boolean_status(fmi2StatusKind_fmi2Terminated);
    assert_eq!(status, OK);
    assert_eq!(terminated, 0);

    // Change a tunable parameter and the inputs, to see that fmi2Reset restores them.
    assert_eq!(inst.set(&[(vr::TAU2_DEACT, 5e-3), (vr::N1, 50.0)]), OK);
    assert_eq!(inst.terminate(), OK);
    // Reads stay legal after fmi2Terminate.
    assert_eq!(inst.get1(vr::THETA), theta);
    assert_eq!(inst.reset(), OK);

    // Instantiated again: reads are illegal, setup is legal again.
    let (status, _) = inst.get_real(&[vr::THETA]);
    assert_eq!(status, ERROR);
    inst.log
        .assert_logged(ERROR, &["fmi2GetReal", "may not be called", "instantiated"]);
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    let after_reset = inst.get(&all);
    for (v, value) in eye::variables::VARIABLES.iter().zip(&after_reset) {
        if let Some(start) = real_start(v) {
            assert_eq!(*value, start, "{} after reset", v.name);
        }
    }
    let value = |vr: u32| after_reset[all.iter().position(|x| *x == vr).unwrap()];
    assert_eq!(value(vr::THETA), 0.0);
    assert_eq!(value(vr::F_T2), value(vr::T0));
    assert_eq!(value(vr::A1), N0);
    assert_eq!(value(vr::THETA_MAX), 90.0);
    assert_eq!(value(vr::TAU2_DEACT), 2.4e-3);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.do_step(0.0, h), OK);

    // Only the one expected error was logged.
    let problems: Vec<_> = inst
        .log
        .all()
        .into_iter()
        .filter(|m| m.status != OK)
        .collect();
    assert_eq!(problems.len(), 1, "{problems:#?}");
    assert!(inst.log.all().iter().all(|m| m.format == "%s"));
    drop(inst);
}

/// Test 2: at the primary position with the start inputs the plant is an exact equilibrium.
#[test]
fn rest_is_exact_for_ten_seconds() {
    let mut inst = Instance::initialized("rest", 10.0, &[]);
    let observed = [
        vr::THETA,
        vr::THETA_DOT,
        vr::F_T1,
        vr::F_T2,
        vr::A1,
        vr::A2,
        vr::S1,
        vr::S1_DOT,
        vr::S2,
        vr::S2_DOT,
    ];
    let initial = inst.get(&observed);
    let h = 1e-3;
    let mut t = 0.0;
    for _ in 0..10_000 {
        assert_eq!(inst.do_step(t, h), OK);
        t += h;
        let now = inst.get(&observed);
        assert_eq!(now[0].to_bits(), 0.0f64.to_bits(), "theta at {t}");
        assert_bits_eq(&now, &initial, "outputs at rest");
    }
    assert_eq!(inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime).1, t);
    inst.log.assert_no_problems();
}

// ---------------------------------------------------------------------------------------------
// Test 3: bad input of every kind.
// ---------------------------------------------------------------------------------------------

#[test]
fn instantiate_refuses_bad_arguments() {
    let wrong = "{00000000-0000-0000-0000-000000000000}";
    let (c, log) = instantiate_raw(&InstantiateArgs {
        guid: Some(wrong),
        ..Default::default()
    });
    assert!(c.is_null());
    log.assert_logged(ERROR, &["fmi2Instantiate", "fmuGUID", wrong, guid()]);

    let (c, log) = instantiate_raw(&InstantiateArgs {
        guid: None,
        ..Default::default()
    });
    assert!(c.is_null());
    log.assert_logged(ERROR, &["fmuGUID is NULL"]);

    for name in [None, Some("")] {
        let (c, log) = instantiate_raw(&InstantiateArgs {
            name,
            ..Default::default()
        });
        assert!(c.is_null(), "instanceName {name:?}");
        log.assert_logged(ERROR, &["instanceName is NULL or empty"]);
    }

    let (c, log) = instantiate_raw(&InstantiateArgs {
        fmu_type: fmi2Type_fmi2ModelExchange,
        ..Default::default()
    });
    if has_model_exchange() {
        assert!(
            !c.is_null(),
            "ModelExchange declared but refused; {}",
            log.dump()
        );
        drop(Instance { c, log });
    } else {
        assert!(c.is_null(), "ModelExchange is not in modelDescription.xml");
        log.assert_logged(ERROR, &["fmuType", "fmi2CoSimulation"]);
    }
    // An fmuType that is neither.
    let (c, log) = instantiate_raw(&InstantiateArgs {
        fmu_type: 7,
        ..Default::default()
    });
    assert!(c.is_null());
    log.assert_logged(ERROR, &["fmuType 7"]);

    // functions = NULL: no logger to report through, but no crash either.
    let (c, log) = instantiate_raw(&InstantiateArgs {
        with_functions: false,
        ..Default::default()
    });
    assert!(c.is_null());
    assert!(log.all().is_empty());

    // A bad GUID without a logger: still refused, silently.
    let (c, _log) = instantiate_raw(&InstantiateArgs {
        guid: Some(wrong),
        with_logger: false,
        ..Default::default()
    });
    assert!(c.is_null());

    // A NULL logger in a valid callback struct is allowed: the instance works silently.
    let (c, log) = instantiate_raw(&InstantiateArgs {
        with_logger: false,
        ..Default::default()
    });
    assert!(!c.is_null());
    let mut inst = Instance { c, log };
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
    assert!(inst.log.all().is_empty());
}

#[test]
fn null_component_is_refused_everywhere() {
    let api = api();
    let c: fmi2Component = ptr::null_mut();
    let vrs = [vr::THETA];
    let mut real = [0.0];
    let mut int = [0];
    let mut boolean = [0];
    let mut string: [fmi2String; 1] = [ptr::null()];
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    let mut bytes = [0 as fmi2Byte; 8];
    let order = [1];
    let mut status = OK;
    let categories = [c"logEvents".as_ptr()];
    let vp = vrs.as_ptr();
    // SAFETY: every argument except the component is valid; the component is NULL, which the
    // FMU must refuse before touching anything.
    let results: Vec<(&str, fmi2Status)> = unsafe {
        vec![
            (
                "SetDebugLogging",
                (api.set_debug_logging)(c, 1, 1, categories.as_ptr()),
            ),
            (
                "SetupExperiment",
                (api.setup_experiment)(c, 0, 0.0, 0.0, 1, 1.0),
            ),
            (
                "EnterInitializationMode",
                (api.enter_initialization_mode)(c),
            ),
            ("ExitInitializationMode", (api.exit_initialization_mode)(c)),
            ("Terminate", (api.terminate)(c)),
            ("Reset", (api.reset)(c)),
            ("GetReal", (api.get_real)(c, vp, 1, real.as_mut_ptr())),
            ("GetInteger", (api.get_integer)(c, vp, 1, int.as_mut_ptr())),
            (
                "GetBoolean",
                (api.get_boolean)(c, vp, 1, boolean.as_mut_ptr()),
            ),
            ("GetString", (api.get_string)(c, vp, 1, string.as_mut_ptr())),
            ("SetReal", (api.set_real)(c, vp, 1, real.as_ptr())),
            ("SetInteger", (api.set_integer)(c, vp, 1, int.as_ptr())),
            ("SetBoolean", (api.set_boolean)(c, vp, 1, boolean.as_ptr())),
            ("SetString", (api.set_string)(c, vp, 1, string.as_ptr())),
            ("GetFMUstate", (api.get_fmu_state)(c, &mut state)),
            ("SetFMUstate", (api.set_fmu_state)(c, state)),
            ("FreeFMUstate", (api.free_fmu_state)(c, &mut state)),
            (
                "SerializedFMUstateSize",
                (api.serialized_fmu_state_size)(c, state, &mut size),
            ),
            (
                "SerializeFMUstate",
                (api.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), bytes.len()),
            ),
            (
                "DeSerializeFMUstate",
                (api.de_serialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut state),
            ),
            (
                "GetDirectionalDerivative",
                (api.get_directional_derivative)(c, vp, 1, vp, 1, real.as_ptr(), real.as_mut_ptr()),
            ),
            (
                "SetRealInputDerivatives",
                (api.set_real_input_derivatives)(c, vp, 1, order.as_ptr(), real.as_ptr()),
            ),
            (
                "GetRealOutputDerivatives",
                (api.get_real_output_derivatives)(c, vp, 1, order.as_ptr(), real.as_mut_ptr()),
            ),
            ("DoStep", (api.do_step)(c, 0.0, 1e-3, 1)),
            ("CancelStep", (api.cancel_step)(c)),
            (
                "GetStatus",
                (api.get_status)(c, fmi2StatusKind_fmi2DoStepStatus, &mut status),
            ),
            (
                "GetRealStatus",
                (api.get_real_status)(c, fmi2StatusKind_fmi2LastSuccessfulTime, real.as_mut_ptr()),
            ),
            (
                "GetIntegerStatus",
                (api.get_integer_status)(c, fmi2StatusKind_fmi2DoStepStatus, int.as_mut_ptr()),
            ),
            (
                "GetBooleanStatus",
                (api.get_boolean_status)(c, fmi2StatusKind_fmi2Terminated, boolean.as_mut_ptr()),
            ),
            (
                "GetStringStatus",
                (api.get_string_status)(c, fmi2StatusKind_fmi2PendingStatus, string.as_mut_ptr()),
            ),
        ]
    };
    for (function, status) in results {
        assert_eq!(status, ERROR, "fmi2{function}(NULL, ...)");
    }
    // Nothing was written through the output pointers.
    assert_eq!(real, [0.0]);
    assert!(state.is_null());
    assert_eq!(size, 0);
    assert_eq!(status, OK);
    // SAFETY: NULL is a no-op for fmi2FreeInstance.
    unsafe { (api.free_instance)(ptr::null_mut()) };
}

#[test]
fn unknown_value_references_are_refused_and_change_nothing() {
    let mut inst = Instance::initialized("unknown-vr", 1.0, &[]);
    let before = inst.snapshot();
    for bad in [0, 7, 12, 31, 99, 123, 999, u32::MAX] {
        let (status, _) = inst.get_real(&[vr::THETA, bad]);
        assert_eq!(status, ERROR, "GetReal vr {bad}");
        inst.log.assert_logged(
            ERROR,
            &["fmi2GetReal", "unknown value reference", &bad.to_string()],
        );
        // A batch with one bad entry after good ones: the good ones are not applied.
        let status = inst.set(&[(vr::N1, 50.0), (vr::TAU1_ACT, 5e-3), (bad, 1.0)]);
        assert_eq!(status, ERROR, "SetReal vr {bad}");
        inst.log.assert_logged(
            ERROR,
            &["fmi2SetReal", "unknown value reference", &bad.to_string()],
        );
    }
    assert_bits_eq(&inst.snapshot(), &before, "after refused calls");
    // Before initialization too.
    let mut fresh = Instance::new("unknown-vr-2", false);
    assert_eq!(fresh.set(&[(vr::M, 2e-5), (500, 1.0)]), ERROR);
    fresh
        .log
        .assert_logged(ERROR, &["unknown value reference 500"]);
    assert_eq!(fresh.enter_init(), OK);
    assert_eq!(fresh.get1(vr::M), 1e-5);
}

#[test]
fn integer_boolean_and_string_access_to_a_real_is_refused() {
    let api = api();
    let inst = Instance::initialized("non-real", 1.0, &[]);
    let c = inst.c;
    let vrs = [vr::THETA];
    let mut int = [7];
    let mut boolean = [7];
    let text = c"x";
    let mut string: [fmi2String; 1] = [text.as_ptr()];
    // SAFETY: live instance, arrays of one element.
    let results = unsafe {
        [
            (
                "fmi2GetInteger",
                (api.get_integer)(c, vrs.as_ptr(), 1, int.as_mut_ptr()),
            ),
            (
                "fmi2GetBoolean",
                (api.get_boolean)(c, vrs.as_ptr(), 1, boolean.as_mut_ptr()),
            ),
            (
                "fmi2GetString",
                (api.get_string)(c, vrs.as_ptr(), 1, string.as_mut_ptr()),
            ),
            (
                "fmi2SetInteger",
                (api.set_integer)(c, vrs.as_ptr(), 1, int.as_ptr()),
            ),
            (
                "fmi2SetBoolean",
                (api.set_boolean)(c, vrs.as_ptr(), 1, boolean.as_ptr()),
            ),
            (
                "fmi2SetString",
                (api.set_string)(c, vrs.as_ptr(), 1, string.as_ptr()),
            ),
        ]
    };
    for (function, status) in results {
        assert_eq!(status, ERROR, "{function}");
        inst.log.assert_logged(
            ERROR,
            &[function, "value reference 1 is theta, a Real variable"],
        );
    }
    assert_eq!(int, [7]);
    assert_eq!(boolean, [7]);
    // An empty request is legal.
    // SAFETY: nvr = 0 with NULL arrays.
    let empty = unsafe {
        [
            (api.get_integer)(c, ptr::null(), 0, ptr::null_mut()),
            (api.set_boolean)(c, ptr::null(), 0, ptr::null()),
            (api.get_string)(c, ptr::null(), 0, ptr::null_mut()),
        ]
    };
    assert_eq!(empty, [OK; 3]);
}

#[test]
fn null_arrays_are_refused() {
    let api = api();
    let inst = Instance::initialized("null-arrays", 1.0, &[]);
    let c = inst.c;
    let vrs = [vr::THETA];
    let mut value = [UNWRITTEN];
    let mut int = [0];
    // SAFETY: live instance; the NULL arrays are what is tested.
    unsafe {
        assert_eq!((api.get_real)(c, ptr::null(), 1, value.as_mut_ptr()), ERROR);
        inst.log
            .assert_logged(ERROR, &["fmi2GetReal", "argument vr is NULL"]);
        assert_eq!((api.get_real)(c, vrs.as_ptr(), 1, ptr::null_mut()), ERROR);
        inst.log
            .assert_logged(ERROR, &["fmi2GetReal", "argument value is NULL"]);
        assert_eq!((api.set_real)(c, ptr::null(), 1, value.as_ptr()), ERROR);
        inst.log
            .assert_logged(ERROR, &["fmi2SetReal", "argument vr is NULL"]);
        assert_eq!((api.set_real)(c, vrs.as_ptr(), 1, ptr::null()), ERROR);
        inst.log
            .assert_logged(ERROR, &["fmi2SetReal", "argument value is NULL"]);
        assert_eq!(
            (api.get_integer)(c, vrs.as_ptr(), 1, ptr::null_mut()),
            ERROR
        );
        inst.log
            .assert_logged(ERROR, &["fmi2GetInteger", "argument value is NULL"]);
        assert_eq!((api.set_integer)(c, ptr::null(), 1, int.as_ptr()), ERROR);
        inst.log
            .assert_logged(ERROR, &["fmi2SetInteger", "argument vr is NULL"]);
        assert_eq!(
            (api.get_integer)(c, ptr::null(), 1, int.as_mut_ptr()),
            ERROR
        );
        // nvr = 0: NULL arrays are fine.
        assert_eq!((api.get_real)(c, ptr::null(), 0, ptr::null_mut()), OK);
        assert_eq!((api.set_real)(c, ptr::null(), 0, ptr::null()), OK);
        // NULL status outputs.
        assert_eq!(
            (api.get_real_status)(c, fmi2StatusKind_fmi2LastSuccessfulTime, ptr::null_mut()),
            ERROR
        );
        inst.log
            .assert_logged(ERROR, &["fmi2GetRealStatus", "NULL"]);
        assert_eq!(
            (api.get_boolean_status)(c, fmi2StatusKind_fmi2Terminated, ptr::null_mut()),
            ERROR
        );
        inst.log
            .assert_logged(ERROR, &["fmi2GetBooleanStatus", "NULL"]);
        // NULL category list with n > 0, and a NULL entry in it.
        assert_eq!((api.set_debug_logging)(c, 1, 1, ptr::null()), ERROR);
        inst.log
            .assert_logged(ERROR, &["fmi2SetDebugLogging", "categories is NULL"]);
        let categories = [ptr::null()];
        assert_eq!((api.set_debug_logging)(c, 1, 1, categories.as_ptr()), ERROR);
        inst.log
            .assert_logged(ERROR, &["fmi2SetDebugLogging", "NULL"]);
    }
    assert_eq!(value, [UNWRITTEN]);
}

#[test]
fn outputs_and_calculated_values_cannot_be_set() {
    let mut inst = Instance::new("outputs", false);
    for (vr, name) in [
        (vr::THETA, "theta"),
        (vr::F_T1, "F_t1"),
        (vr::S1, "s1"),
        (vr::T0, "T0"),
    ] {
        assert_eq!(inst.set(&[(vr, 1.0)]), ERROR, "{name} in instantiated");
        inst.log
            .assert_logged(ERROR, &["variable", name, "may not be set", "instantiated"]);
    }
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.set(&[(vr::N1, 30.0), (vr::THETA, 1.0)]), ERROR);
    inst.log
        .assert_logged(ERROR, &["variable theta (output", "initializationMode"]);
    assert_eq!(
        inst.get1(vr::N1),
        N0,
        "the good entry before the bad one was applied"
    );
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.set(&[(vr::THETA_DOT, 1.0)]), ERROR);
    inst.log
        .assert_logged(ERROR, &["variable theta_dot (output", "stepComplete"]);
    assert_eq!(inst.get1(vr::THETA), 0.0);
    assert_eq!(inst.get1(vr::THETA_DOT), 0.0);
}

#[test]
fn fixed_parameters_freeze_at_initialization_tunables_and_inputs_do_not() {
    let mut inst = Instance::new("tunable", false);
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    // Fixed parameters are settable in initialization mode; T0 follows them.
    assert_eq!(inst.set(&[(vr::M, 1.5e-5)]), OK);
    assert_eq!(inst.get1(vr::M), 1.5e-5);
    assert_eq!(inst.set(&[(vr::M, 1e-5)]), OK);
    assert_eq!(inst.exit_init(), OK);
    for (vr, name) in [
        (vr::M, "M"),
        (vr::J, "J"),
        (vr::THETA_MAX, "theta_max"),
        (vr::RK4_SUBSTEP, "rk4_substep"),
        (vr::N0, "N0"),
    ] {
        let before = inst.get1(vr);
        assert_eq!(inst.set(&[(vr, before * 2.0)]), ERROR, "{name}");
        inst.log
            .assert_logged(ERROR, &["variable", name, "fixed", "stepComplete"]);
        assert_eq!(inst.get1(vr), before);
    }
    // A tunable parameter and the inputs are accepted between steps.
    assert_eq!(
        inst.set(&[(vr::TAU1_ACT, 7.7e-3), (vr::N1, 165.0), (vr::N2, 0.5)]),
        OK
    );
    assert_eq!(
        inst.get(&[vr::TAU1_ACT, vr::N1, vr::N2]),
        [7.7e-3, 165.0, 0.5]
    );
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
    assert!(inst.get1(vr::THETA) > 0.0);
    // After fmi2Terminate nothing may be set.
    assert_eq!(inst.terminate(), OK);
    assert_eq!(inst.set(&[(vr::N1, 20.0)]), ERROR);
    inst.log
        .assert_logged(ERROR, &["fmi2SetReal", "terminated"]);
    assert_eq!(inst.get1(vr::N1), 165.0);
}

#[test]
fn non_finite_values_are_rejected_naming_the_variable() {
    let mut inst = Instance::new("non-finite", false);
    let cases = [
        (vr::N1, "N1"),
        (vr::N2, "N2"),
        (vr::M, "M"),
        (vr::TAU1_ACT, "tau1_act"),
        (vr::PE_C, "pe_c"),
        (vr::S0, "s0"),
        (vr::THETA_MAX, "theta_max"),
    ];
    let check = |inst: &mut Instance, cases: &[(u32, &str)]| {
        for &(vr, name) in cases {
            let before = inst.get_real(&[vr]).1[0];
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                inst.log.clear();
                assert_eq!(inst.set(&[(vr, bad)]), ERROR, "{name} = {bad}");
                inst.log
                    .assert_logged(ERROR, &[&format!("{name} = {bad} rejected")]);
            }
            let after = inst.get_real(&[vr]).1[0];
            assert_eq!(after.to_bits(), before.to_bits(), "{name} changed");
        }
    };
    // Instantiated: values cannot be read back yet, so check after entering initialization.
    check(&mut inst, &cases);
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    for &(vr, name) in &cases {
        assert_eq!(
            inst.get1(vr),
            start_value(vr).unwrap(),
            "{name} after refused sets"
        );
    }
    check(&mut inst, &cases);
    assert_eq!(inst.exit_init(), OK);
    check(
        &mut inst,
        &cases[..4]
            .iter()
            .copied()
            .filter(|c| c.0 != vr::M)
            .collect::<Vec<_>>(),
    );
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
    assert_eq!(
        inst.get1(vr::THETA),
        0.0,
        "rest was disturbed by a refused value"
    );
}

#[test]
fn out_of_range_parameters_are_rejected_naming_the_parameter() {
    let mut inst = Instance::new("range", false);
    for (vr, name, bad) in [
        (vr::M, "M", -1.0),
        (vr::M, "M", 0.0),
        (vr::J, "J", 0.0),
        (vr::B, "B", -0.1),
        (vr::TAU1_ACT, "tau1_act", 0.0),
        (vr::TAU2_DEACT, "tau2_deact", -1e-3),
        (vr::PE_C, "pe_c", 0.0),
        (vr::RK4_SUBSTEP, "rk4_substep", 0.0),
        (vr::RK4_SUBSTEP, "rk4_substep", -1e-5),
        (vr::THETA_MAX, "theta_max", 0.0),
        (vr::N0, "N0", -1.0),
    ] {
        inst.log.clear();
        assert_eq!(inst.set(&[(vr, bad)]), ERROR, "{name} = {bad}");
        inst.log.assert_logged(
            ERROR,
            &[&format!("{name} = {bad} rejected"), "nothing was changed"],
        );
    }
    // Boundary values that are admissible.
    assert_eq!(inst.set(&[(vr::B, 0.0)]), OK);
    assert_eq!(inst.set(&[(vr::B, 0.06)]), OK);
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    for v in &eye::variables::VARIABLES {
        if let Some(start) = real_start(v) {
            assert_eq!(inst.get1(v.value_reference), start, "{}", v.name);
        }
    }
    assert_eq!(inst.exit_init(), OK);
    inst.log.clear();
    assert_eq!(inst.set(&[(vr::TAU1_ACT, 0.0)]), ERROR);
    inst.log.assert_logged(ERROR, &["tau1_act = 0 rejected"]);
    assert_eq!(inst.get1(vr::TAU1_ACT), 9.7e-3);
}

#[test]
fn calls_in_the_wrong_state_are_refused_and_the_instance_still_works() {
    let mut inst = Instance::new("states", false);
    // Right after fmi2Instantiate.
    let (status, values) = inst.get_real(&[vr::THETA]);
    assert_eq!(status, ERROR);
    assert_eq!(values, [UNWRITTEN]);
    inst.log.assert_logged(
        ERROR,
        &["fmi2GetReal may not be called in state instantiated"],
    );
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2DoStep may not be called in state instantiated"],
    );
    assert_eq!(inst.terminate(), ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2Terminate may not be called in state instantiated"],
    );
    assert_eq!(inst.exit_init(), ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2ExitInitializationMode may not be called in state instantiated"],
    );
    assert_eq!(
        inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime).0,
        ERROR
    );
    inst.log
        .assert_logged(ERROR, &["fmi2GetRealStatus may not be called"]);

    // The normal sequence still succeeds.
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.enter_init(), ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2EnterInitializationMode may not be called in state initializationMode"],
    );
    assert_eq!(inst.setup(0.0, Some(1.0)), ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2SetupExperiment may not be called in state initializationMode"],
    );
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2DoStep may not be called in state initializationMode"],
    );
    assert_eq!(inst.terminate(), ERROR);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.exit_init(), ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2ExitInitializationMode may not be called in state stepComplete"],
    );
    assert_eq!(inst.setup(0.0, Some(2.0)), ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2SetupExperiment may not be called in state stepComplete"],
    );
    assert_eq!(inst.enter_init(), ERROR);
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
    assert_eq!(
        inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime),
        (OK, 1e-3)
    );
    assert_eq!(inst.terminate(), OK);
    assert_eq!(inst.terminate(), ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2Terminate may not be called in state terminated"],
    );
    assert_eq!(inst.do_step(1e-3, 1e-3), ERROR);
    inst.log
        .assert_logged(ERROR, &["fmi2DoStep may not be called in state terminated"]);
    assert_eq!(inst.get1(vr::THETA), 0.0);
    // fmi2Reset works from terminated, and the instance runs again.
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
}

#[test]
fn bad_communication_steps_are_refused() {
    let mut inst = Instance::initialized("steps", 0.003, &[(vr::N1, 30.0)]);
    for bad in [0.0, -0.0, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        inst.log.clear();
        assert_eq!(inst.do_step(0.0, bad), ERROR, "step size {bad}");
        inst.log.assert_logged(
            ERROR,
            &[
                "fmi2DoStep",
                &format!("communicationStepSize = {bad}"),
                "> 0",
            ],
        );
    }
    for bad in [1e-3, -1e-3, 0.5, f64::NAN] {
        inst.log.clear();
        assert_eq!(inst.do_step(bad, 1e-3), ERROR, "communication point {bad}");
        inst.log.assert_logged(
            ERROR,
            &["currentCommunicationPoint", "is not the FMU's time"],
        );
    }
    assert_eq!(inst.do_step(0.0, 0.0031), ERROR);
    inst.log.assert_logged(ERROR, &["beyond the stopTime"]);
    assert_eq!(
        inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime),
        (OK, 0.0)
    );
    assert_eq!(inst.get1(vr::THETA), 0.0, "a refused step moved the eye");
    // Three 1 ms steps end exactly at the stop time (up to round-off); the next is refused.
    let mut t = 0.0;
    for _ in 0..3 {
        assert_eq!(inst.do_step(t, 1e-3), OK, "{}", inst.log.dump());
        t += 1e-3;
    }
    assert!(inst.get1(vr::THETA) > 0.0);
    let before = inst.snapshot();
    assert_eq!(inst.do_step(t, 1e-3), ERROR);
    inst.log
        .assert_logged(ERROR, &["beyond the stopTime 0.003"]);
    assert_bits_eq(&inst.snapshot(), &before, "after a refused step");
    assert_eq!(
        inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime),
        (OK, t)
    );

    // Bad experiment set-ups.
    let mut other = Instance::new("setup", false);
    assert_eq!(other.setup(1.0, Some(0.5)), ERROR);
    other
        .log
        .assert_logged(ERROR, &["stopTime = 0.5", ">= startTime"]);
    assert_eq!(other.setup(f64::NAN, None), ERROR);
    other
        .log
        .assert_logged(ERROR, &["startTime = NaN is not finite"]);
    assert_eq!(other.setup(0.0, Some(f64::INFINITY)), ERROR);
    // A start time other than 0 is honoured.
    assert_eq!(other.setup(2.0, None), OK);
    assert_eq!(other.enter_init(), OK);
    assert_eq!(other.exit_init(), OK);
    assert_eq!(other.do_step(0.0, 1e-3), ERROR);
    assert_eq!(other.do_step(2.0, 1e-3), OK);
    assert_eq!(
        other.real_status(fmi2StatusKind_fmi2LastSuccessfulTime),
        (OK, 2.001)
    );
}

/// Steps with `drive(ms)` until a step returns something other than fmi2OK; checks that the
/// state and time are kept bit for bit across that step. Returns the status, the step index and
/// the communication point of the refused step.
fn step_until_refused(
    inst: &mut Instance,
    drive: impl Fn(u32) -> (f64, f64),
    max: u32,
) -> (fmi2Status, u32, f64) {
    let h = 1e-3;
    let mut t = 0.0;
    for ms in 0..max {
        let (n1, n2) = drive(ms);
        assert_eq!(inst.set(&[(vr::N1, n1), (vr::N2, n2)]), OK);
        let before = inst.snapshot();
        let status = inst.do_step(t, h);
        if status != OK {
            assert_bits_eq(&inst.snapshot(), &before, "state across the refused step");
            let (s, last) = inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime);
            assert_eq!(s, OK);
            assert_eq!(last.to_bits(), t.to_bits(), "last successful time");
            return (status, ms, t);
        }
        t += h;
    }
    panic!(
        "no step was refused in {max} steps; log:\n{}",
        inst.log.dump()
    );
}

#[test]
fn numerical_blow_up_is_discarded_with_the_state_kept() {
    let mut inst = Instance::new("blow-up", false);
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    // 1 ms is far above the RK4 stability limit (about 0.34 ms at rest, model.md §7). theta_max
    // is lifted so that the state overflows to non-finite values instead of hitting the angle
    // limit first (that path is tested below); the state grows by about 1e5 per 10 ms, and the
    // first step whose end is faster than model::SPEED_LIMIT is discarded, long before the
    // overflow (a_step_stops_at_the_first_non_finite_state tests that within one step).
    assert_eq!(
        inst.set(&[(vr::RK4_SUBSTEP, 1e-3), (vr::THETA_MAX, f64::MAX)]),
        OK
    );
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), WARNING);
    inst.log
        .assert_logged(WARNING, &["rk4_substep = 0.001", "stability limit"]);
    let (status, ms, t) = step_until_refused(&mut inst, ten_degree_drive, 1000);
    assert!(
        status == DISCARD || status == ERROR,
        "status {status} at step {ms}"
    );
    inst.log.assert_logged(
        status,
        &[
            &format!("step from t = {t} s by 0.001 s discarded"),
            "unphysical state",
            "beyond the speed limit",
        ],
    );
    // The discarded step is not counted as terminated.
    let (s, terminated) = inst.boolean_status(fmi2StatusKind_fmi2Terminated);
    assert_eq!((s, terminated), (OK, 0));
    assert_eq!(inst.terminate(), OK);
}

#[test]
fn a_step_beyond_theta_max_is_discarded_with_the_state_kept() {
    let mut inst = Instance::initialized("theta-max", 1.0, &[(vr::THETA_MAX, 2.0)]);
    let (status, ms, _) = step_until_refused(&mut inst, ten_degree_drive, 100);
    assert_eq!(status, DISCARD);
    assert!(ms > 0);
    let theta = inst.get1(vr::THETA);
    assert!(theta.abs() <= 2.0 && theta > 1.0, "theta kept at {theta}");
    inst.log
        .assert_logged(DISCARD, &["beyond theta_max = 2 deg", "state at t ="]);
    assert!(
        inst.log
            .all()
            .iter()
            .all(|m| m.status == OK || m.status == DISCARD),
        "{}",
        inst.log.dump()
    );
}

#[test]
fn debug_logging_categories() {
    let mut inst = Instance::new("logging", false);
    // Debug categories are off by default: no event messages.
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert!(inst.log.find(OK, &[]).is_empty(), "{}", inst.log.dump());
    // An unknown name is refused, and the whole call has no effect.
    assert_eq!(
        inst.set_debug_logging(true, &["logEvents", "logNonsense"]),
        ERROR
    );
    inst.log.assert_logged(
        ERROR,
        &["unknown log category \"logNonsense\"", "logEvents"],
    );
    assert_eq!(inst.enter_init(), OK);
    assert!(inst.log.find(OK, &[]).is_empty(), "{}", inst.log.dump());
    // Every declared category is accepted.
    for category in [
        "logEvents",
        "logCalls",
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
    ] {
        assert_eq!(inst.set_debug_logging(true, &[category]), OK, "{category}");
    }
    assert_eq!(inst.set_debug_logging(false, &["logCalls"]), OK);
    inst.log.clear();
    assert_eq!(inst.set(&[(vr::TAU1_ACT, 9.0e-3)]), OK);
    assert_eq!(inst.exit_init(), OK);
    let events: Vec<_> = inst
        .log
        .all()
        .into_iter()
        .filter(|m| m.category == "logEvents")
        .collect();
    assert!(
        events
            .iter()
            .any(|m| m.text.contains("parameter tau1_act = 0.009")),
        "{events:#?}"
    );
    assert!(
        events
            .iter()
            .any(|m| m.text.contains("initialized at t = 0 s")),
        "{events:#?}"
    );
    assert!(
        events
            .iter()
            .all(|m| m.status == OK && m.instance == "logging")
    );
    // logCalls on: every call is traced with its arguments.
    assert_eq!(inst.set_debug_logging(true, &["logCalls"]), OK);
    inst.log.clear();
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
    inst.log.assert_logged(
        OK,
        &["fmi2DoStep(currentCommunicationPoint=0, communicationStepSize=0.001)"],
    );
    // No names: every debug category follows the flag.
    assert_eq!(inst.set_debug_logging(false, &[]), OK);
    inst.log.clear();
    assert_eq!(inst.do_step(1e-3, 1e-3), OK);
    assert_eq!(inst.terminate(), OK);
    assert!(inst.log.all().is_empty(), "{}", inst.log.dump());
    // Status categories can be switched off by name: the error is still returned, not logged.
    assert_eq!(inst.set_debug_logging(false, &["logStatusError"]), OK);
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    assert!(inst.log.all().is_empty(), "{}", inst.log.dump());

    // loggingOn = fmi2True at fmi2Instantiate turns the debug categories on.
    let verbose = Instance::new("verbose", true);
    verbose
        .log
        .assert_logged(OK, &["instantiated \"verbose\"", guid()]);
}

#[test]
fn cancel_step_and_status_queries() {
    let api = api();
    let mut inst = Instance::initialized("status", 1.0, &[]);
    assert_eq!(inst.do_step(0.0, 1e-3), OK);
    // SAFETY: live instance.
    assert_eq!(unsafe { (api.cancel_step)(inst.c) }, ERROR);
    inst.log.assert_logged(
        ERROR,
        &["fmi2CancelStep may not be called in state stepComplete"],
    );
    let mut status = 99;
    let mut int = 99;
    let mut string: fmi2String = ptr::null();
    // SAFETY: live instance; outputs writable.
    unsafe {
        for kind in [
            fmi2StatusKind_fmi2DoStepStatus,
            fmi2StatusKind_fmi2PendingStatus,
        ] {
            assert_eq!(
                (api.get_status)(inst.c, kind, &mut status),
                ERROR,
                "kind {kind}"
            );
        }
        inst.log
            .assert_logged(ERROR, &["fmi2GetStatus", "DoStepStatus is not available"]);
        assert_eq!(
            (api.get_integer_status)(inst.c, fmi2StatusKind_fmi2DoStepStatus, &mut int),
            ERROR
        );
        inst.log.assert_logged(ERROR, &["fmi2GetIntegerStatus"]);
        assert_eq!(
            (api.get_string_status)(inst.c, fmi2StatusKind_fmi2PendingStatus, &mut string),
            ERROR
        );
        inst.log.assert_logged(
            ERROR,
            &["fmi2GetStringStatus", "PendingStatus is not available"],
        );
        assert_eq!((api.get_status)(inst.c, 42, &mut status), ERROR);
        inst.log
            .assert_logged(ERROR, &["unknown fmi2StatusKind 42"]);
    }
    assert_eq!((status, int), (99, 99));
    assert!(string.is_null());
    assert_eq!(inst.real_status(fmi2StatusKind_fmi2DoStepStatus).0, ERROR);
    assert_eq!(
        inst.boolean_status(fmi2StatusKind_fmi2DoStepStatus).0,
        ERROR
    );
    assert_eq!(
        inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime),
        (OK, 1e-3)
    );
    assert_eq!(inst.boolean_status(fmi2StatusKind_fmi2Terminated), (OK, 0));
    // The instance is unaffected.
    assert_eq!(inst.do_step(1e-3, 1e-3), OK);
}

/// Functions whose capability flag is false in modelDescription.xml must be refused with a
/// logged reason (FMI 2.0 §2.1.8, §4.2.2); when a flag is true the function must work.
#[test]
fn optional_capabilities_follow_the_model_description() {
    let api = api();
    let inst = Instance::initialized("capabilities", 1.0, &[]);
    let c = inst.c;
    let refused = |function: &str, capability: &str, status: fmi2Status| {
        assert_eq!(status, ERROR, "{function}");
        inst.log.assert_logged(
            ERROR,
            &[
                &format!("{function} is not supported by this FMU"),
                capability,
            ],
        );
    };
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut size = 12345usize;
    let mut bytes = [0 as fmi2Byte; 16];
    // SAFETY (all blocks below): live instance; every array is valid for the sizes given.
    if capability("canGetAndSetFMUstate") {
        unsafe {
            assert_eq!(
                (api.get_fmu_state)(c, &mut state),
                OK,
                "{}",
                inst.log.dump()
            );
            assert!(!state.is_null());
            assert_eq!((api.set_fmu_state)(c, state), OK, "{}", inst.log.dump());
            assert_eq!((api.free_fmu_state)(c, &mut state), OK);
            assert!(
                state.is_null(),
                "fmi2FreeFMUstate must set *FMUstate = NULL"
            );
        }
    } else {
        unsafe {
            let f = "canGetAndSetFMUstate";
            refused("fmi2GetFMUstate", f, (api.get_fmu_state)(c, &mut state));
            refused("fmi2SetFMUstate", f, (api.set_fmu_state)(c, state));
            refused("fmi2FreeFMUstate", f, (api.free_fmu_state)(c, &mut state));
        }
        assert!(state.is_null());
    }
    if capability("canSerializeFMUstate") {
        unsafe {
            assert_eq!((api.get_fmu_state)(c, &mut state), OK);
            assert_eq!((api.serialized_fmu_state_size)(c, state, &mut size), OK);
            assert!(size > 0 && size != 12345);
            let mut buffer = vec![0 as fmi2Byte; size];
            assert_eq!(
                (api.serialize_fmu_state)(c, state, buffer.as_mut_ptr(), size),
                OK
            );
            let mut copy: fmi2FMUstate = ptr::null_mut();
            assert_eq!(
                (api.de_serialize_fmu_state)(c, buffer.as_ptr(), size, &mut copy),
                OK,
                "{}",
                inst.log.dump()
            );
            assert!(!copy.is_null());
            assert_eq!((api.free_fmu_state)(c, &mut copy), OK);
            assert_eq!((api.free_fmu_state)(c, &mut state), OK);
        }
    } else {
        unsafe {
            let f = "canSerializeFMUstate";
            refused(
                "fmi2SerializedFMUstateSize",
                f,
                (api.serialized_fmu_state_size)(c, state, &mut size),
            );
            refused(
                "fmi2SerializeFMUstate",
                f,
                (api.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), bytes.len()),
            );
            refused(
                "fmi2DeSerializeFMUstate",
                f,
                (api.de_serialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut state),
            );
        }
        assert!(state.is_null());
        assert_eq!(size, 12345);
    }
    let vrs = [vr::THETA];
    let known = [vr::N1];
    let order = [1];
    let dv = [1.0];
    let mut out = [UNWRITTEN];
    let status = unsafe {
        (api.get_directional_derivative)(
            c,
            vrs.as_ptr(),
            1,
            known.as_ptr(),
            1,
            dv.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    if capability("providesDirectionalDerivative") {
        assert_eq!(status, OK, "{}", inst.log.dump());
        assert!(out[0].is_finite() && out[0] != UNWRITTEN);
    } else {
        refused(
            "fmi2GetDirectionalDerivative",
            "providesDirectionalDerivative",
            status,
        );
        assert_eq!(out, [UNWRITTEN]);
    }
    // canInterpolateInputs="false" and maxOutputDerivativeOrder="0" are fixed by design.
    assert!(!capability("canInterpolateInputs"));
    assert!(model_description().contains("maxOutputDerivativeOrder=\"0\""));
    unsafe {
        refused(
            "fmi2SetRealInputDerivatives",
            "canInterpolateInputs",
            (api.set_real_input_derivatives)(c, known.as_ptr(), 1, order.as_ptr(), dv.as_ptr()),
        );
        refused(
            "fmi2GetRealOutputDerivatives",
            "maxOutputDerivativeOrder",
            (api.get_real_output_derivatives)(c, vrs.as_ptr(), 1, order.as_ptr(), out.as_mut_ptr()),
        );
    }
    // The refused calls did not disturb the instance.
    assert_eq!(inst.get1(vr::N1), N0);
    assert_eq!(inst.get1(vr::THETA), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Test 4: negative tendon force.
// ---------------------------------------------------------------------------------------------

#[test]
fn a_negative_tendon_force_warns_once_and_stepping_continues() {
    let amplitude = 30.0;
    let mut inst = Instance::initialized(
        "negative-tendon",
        1.0,
        &[(vr::TAU1_ACT, (11.7 - 0.2 * amplitude) * 1e-3)],
    );
    let h = 1e-3;
    let mut t = 0.0;
    let mut warnings = 0;
    let mut min_force = f64::INFINITY;
    let mut first_negative = None;
    for ms in 0..400 {
        // The 30 deg pulse-step, then all drive cut at 150 ms.
        let (n1, n2) = pulse_step_then_drive_cut(amplitude, ms);
        assert_eq!(inst.set(&[(vr::N1, n1), (vr::N2, n2)]), OK);
        let status = inst.do_step(t, h);
        t += h;
        let forces = inst.get(&[vr::F_T1, vr::F_T2]);
        let lowest = forces[0].min(forces[1]);
        min_force = min_force.min(lowest);
        match status {
            OK => {}
            WARNING => {
                warnings += 1;
                assert!(lowest < 0.0, "warning without a negative force at {t}");
            }
            other => panic!("step at {t} returned {other}; log:\n{}", inst.log.dump()),
        }
        if lowest < 0.0 && first_negative.is_none() {
            first_negative = Some(t);
            assert_eq!(
                status, WARNING,
                "first negative tendon force at {t} not reported"
            );
        }
    }
    assert_eq!(warnings, 1, "warnings");
    assert!(
        min_force < 0.0,
        "no negative tendon force (min {min_force})"
    );
    assert!(
        min_force > -20.0,
        "implausibly negative tendon force {min_force}"
    );
    let logged = inst.log.find(WARNING, &["tendon force went negative"]);
    assert_eq!(logged.len(), 1, "{}", inst.log.dump());
    assert_eq!(logged[0].category, "logStatusWarning");
    assert!(
        logged[0]
            .text
            .contains(&format!("t = {} s", first_negative.unwrap()))
    );
    assert!(inst.get1(vr::THETA).is_finite());
}

// ---------------------------------------------------------------------------------------------
// Test 5: independent instances, also on concurrent threads.
// ---------------------------------------------------------------------------------------------

/// A saccade of `amplitude` deg (negative: towards muscle 2, with the muscles' drives and time
/// constants swapped, model.md §5) for `steps` 1 ms steps.
struct Saccade {
    amplitude: f64,
    steps: u32,
}

impl Saccade {
    /// Parameters set before initialization.
    fn parameters(&self) -> Vec<(u32, f64)> {
        let a = self.amplitude.abs();
        let agonist_act = (11.7 - 0.2 * a) * 1e-3;
        let (t1a, t1d, t2a, t2d) = (agonist_act, 2.0e-3, 1.9e-3, 2.4e-3);
        if self.amplitude >= 0.0 {
            vec![
                (vr::TAU1_ACT, t1a),
                (vr::TAU1_DEACT, t1d),
                (vr::TAU2_ACT, t2a),
                (vr::TAU2_DEACT, t2d),
            ]
        } else {
            vec![
                (vr::TAU1_ACT, t2a),
                (vr::TAU1_DEACT, t2d),
                (vr::TAU2_ACT, t1a),
                (vr::TAU2_DEACT, t1d),
            ]
        }
    }

    fn drive(&self, ms: u32) -> (f64, f64) {
        let (agonist, antagonist) = pulse_step(self.amplitude.abs(), ms);
        if self.amplitude >= 0.0 {
            (agonist, antagonist)
        } else {
            (antagonist, agonist)
        }
    }

    fn start(&self, name: &str) -> Instance {
        Instance::initialized(name, 1.0, &self.parameters())
    }

    /// One step; returns the ten states after it.
    fn step(&self, inst: &mut Instance, ms: u32) -> Vec<f64> {
        let (n1, n2) = self.drive(ms);
        assert_eq!(inst.set(&[(vr::N1, n1), (vr::N2, n2)]), OK);
        let t = f64::from(ms) * 1e-3;
        // Keep the FMU's own time to avoid accumulated round-off mismatches.
        let (_, now) = inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime);
        assert!((now - t).abs() < 1e-9);
        let status = inst.do_step(now, 1e-3);
        assert!(
            status == OK,
            "step {ms} returned {status}: {}",
            inst.log.dump()
        );
        inst.get(&vr::STATES)
    }

    fn run(&self, name: &str) -> Vec<Vec<f64>> {
        let mut inst = self.start(name);
        (0..self.steps).map(|ms| self.step(&mut inst, ms)).collect()
    }
}

/// The mirror image of a state vector of model.md §2 (θ → −θ, muscles swapped).
fn mirror(z: &[f64]) -> Vec<f64> {
    vec![
        -z[0], -z[1], -z[4], -z[5], -z[2], -z[3], z[7], z[6], z[9], z[8],
    ]
}

fn assert_trajectories_bit_equal(a: &[Vec<f64>], b: &[Vec<f64>], what: &str) {
    assert_eq!(a.len(), b.len());
    for (ms, (x, y)) in a.iter().zip(b).enumerate() {
        assert_bits_eq(x, y, &format!("{what} after step {ms}"));
    }
}

#[test]
fn mirror_saccades_on_two_threads_are_exact_mirror_images() {
    let plus = Saccade {
        amplitude: 10.0,
        steps: 150,
    };
    let minus = Saccade {
        amplitude: -10.0,
        steps: 150,
    };
    let (a, b) = std::thread::scope(|scope| {
        let a = scope.spawn(|| plus.run("plus"));
        let b = scope.spawn(|| minus.run("minus"));
        (a.join().unwrap(), b.join().unwrap())
    });
    let peak = a.iter().map(|z| z[1]).fold(0.0, f64::max);
    assert!((395.0..=410.0).contains(&peak), "peak {peak}");
    for (ms, (za, zb)) in a.iter().zip(&b).enumerate() {
        // `==` on reals: exact equality (0.0 == -0.0 covers the rest value of a mirrored 0).
        for (i, (x, y)) in zb.iter().zip(mirror(za)).enumerate() {
            assert!(
                *x == y,
                "step {ms}, state z{}: {x:e} vs mirror {y:e}",
                i + 1
            );
        }
        assert_eq!(
            za[6].to_bits(),
            zb[7].to_bits(),
            "F_t1_a vs F_t2_b at step {ms}"
        );
        assert_eq!(zb[0], -za[0]);
    }
    // And the same as the saccade run alone on this thread.
    assert_trajectories_bit_equal(&a, &plus.run("plus-alone"), "+10 deg threaded vs alone");
    assert_trajectories_bit_equal(&b, &minus.run("minus-alone"), "-10 deg threaded vs alone");
}

#[test]
fn eight_instances_on_four_threads_do_not_interfere() {
    let saccades: Vec<Saccade> = [5.0, -5.0, 10.0, -10.0, 15.0, -15.0, 20.0, -20.0]
        .into_iter()
        .map(|amplitude| Saccade {
            amplitude,
            steps: 60,
        })
        .collect();
    // Each thread owns two instances and steps them alternately.
    let threaded: Vec<Vec<Vec<f64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = saccades
            .chunks(2)
            .enumerate()
            .map(|(k, pair)| {
                scope.spawn(move || {
                    let mut instances: Vec<Instance> = pair
                        .iter()
                        .enumerate()
                        .map(|(j, s)| s.start(&format!("thread{k}-{j}")))
                        .collect();
                    let mut out = vec![Vec::new(); pair.len()];
                    for ms in 0..pair[0].steps {
                        for (j, s) in pair.iter().enumerate() {
                            out[j].push(s.step(&mut instances[j], ms));
                        }
                    }
                    for inst in &instances {
                        inst.log.assert_no_problems();
                    }
                    out
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert_eq!(threaded.len(), saccades.len());
    for (k, (s, trajectory)) in saccades.iter().zip(&threaded).enumerate() {
        let alone = s.run(&format!("alone{k}"));
        assert_trajectories_bit_equal(trajectory, &alone, &format!("{} deg", s.amplitude));
        let end = trajectory.last().unwrap()[0];
        assert!(
            end.signum() == s.amplitude.signum() && end.abs() > 0.5 * s.amplitude.abs(),
            "{} deg saccade at {end}",
            s.amplitude
        );
    }
    // Mirror pairs are exact mirror images, instance by instance.
    for pair in threaded.chunks(2) {
        for (za, zb) in pair[0].iter().zip(&pair[1]) {
            assert!(zb.iter().zip(mirror(za)).all(|(x, y)| *x == y));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Every call returns promptly: the work of one fmi2DoStep is bounded (defect 1 of issue 7).
// ---------------------------------------------------------------------------------------------

/// Runs `step` on a fresh initialized instance on another thread; fails the test if the call does
/// not return within `limit`. Returns the status, whether the state was kept, and the log.
fn step_with_deadline(
    h: f64,
    set: &[(u32, f64)],
    limit: std::time::Duration,
) -> (fmi2Status, bool, String) {
    let set = set.to_vec();
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut inst = Instance::new("deadline", false);
        assert_eq!(inst.setup(0.0, None), OK);
        assert_eq!(inst.set(&set), OK);
        assert_eq!(inst.enter_init(), OK);
        assert!(
            matches!(inst.exit_init(), OK | WARNING),
            "{}",
            inst.log.dump()
        );
        let before = inst.snapshot();
        let status = inst.do_step(0.0, h);
        let kept = inst.snapshot() == before
            && inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime).1 == 0.0;
        let _ = sender.send((status, kept, inst.log.dump()));
    });
    receiver
        .recv_timeout(limit)
        .unwrap_or_else(|_| panic!("fmi2DoStep(0, {h:e}) did not return within {limit:?}"))
}

/// The reason of a too-long step gives the exact substep count ceil(h / rk4_substep), counted
/// in f64 (not saturated at u64::MAX), and prints huge numbers in exponent form, not 300 digits.
#[test]
fn the_reason_of_a_too_long_step_is_exact_and_readable() {
    let limit = std::time::Duration::from_secs(60);
    for (h, needle) in [
        (
            1e4,
            "a step of 10000 s needs 1000000000 RK4 substeps of at most rk4_substep = 0.00001 s",
        ),
        (1e7, "a step of 10000000 s needs 1000000000000 RK4 substeps"),
        (1e300, "a step of 1e300 s needs 1e305 RK4 substeps"),
    ] {
        let (status, _, log) = step_with_deadline(h, &[], limit);
        assert_eq!(status, DISCARD, "{log}");
        assert!(
            log.contains(needle),
            "DoStep(0, {h:e}): {needle:?} not in\n{log}"
        );
        assert!(log.contains("step from t = 0 s by "), "{log}");
        assert!(!log.contains("18446744073709551615"), "{log}");
        assert!(
            log.lines().all(|l| l.len() < 600),
            "a readable message: {log}"
        );
    }
}

#[test]
fn a_step_that_needs_too_many_substeps_is_refused_promptly_with_the_state_kept() {
    let limit = std::time::Duration::from_secs(60);
    for h in [1e4, 1e300, 1e7] {
        let (status, kept, log) = step_with_deadline(h, &[], limit);
        assert_eq!(status, DISCARD, "DoStep(0, {h:e}); log:\n{log}");
        assert!(kept, "DoStep(0, {h:e}) changed the state");
        assert!(
            log.contains("substeps") && log.contains("at most 1000000"),
            "the reason names the bound; log:\n{log}"
        );
    }
    // The bound is exact: 10 s + 10 µs needs 1,000,001 substeps of 10 µs and is refused; 1 s
    // (100,000 substeps) is one call's work.
    let (status, kept, log) = step_with_deadline(10.0 + 1e-5, &[], limit);
    assert_eq!(status, DISCARD, "{log}");
    assert!(kept && log.contains("needs 1000001 RK4 substeps"), "{log}");
    let (status, kept, log) = step_with_deadline(1.0, &[], limit);
    assert_eq!(status, OK, "{log}");
    assert!(!kept);
}

#[test]
fn a_step_stops_at_the_first_non_finite_state() {
    // rk4_substep far above the stability limit: the state overflows within a few substeps of a
    // 10 s step; the step must end there (promptly), not run its 1000 substeps on NaN.
    let (status, kept, log) = step_with_deadline(
        10.0,
        &[(vr::RK4_SUBSTEP, 1e-2), (vr::N1, 100.0)],
        std::time::Duration::from_secs(60),
    );
    assert_eq!(status, DISCARD, "{log}");
    assert!(kept);
    assert!(log.contains("non-finite"), "{log}");
}

/// The communication point must be the FMU's time up to 1 ns plus a few ulps of t (4 ε·|t|,
/// 0.9 ms at 1e12 s), at any magnitude of time: a relative tolerance of 1e-9·|t| let a step 500 s
/// away from the FMU's time through at t = 1e12 s (defect 4 of issue 7); one 1 ms step away is
/// refused there too.
#[test]
fn the_step_start_check_is_absolute_at_any_time() {
    let mut inst = Instance::new("late", false);
    assert_eq!(inst.setup(1e12, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    let before = inst.snapshot();
    for wrong in [1e12 + 500.0, 1e12 - 500.0, 1e12 + 1e-3] {
        inst.log.clear();
        assert_eq!(inst.do_step(wrong, 1e-3), ERROR, "DoStep({wrong})");
        inst.log.assert_logged(
            ERROR,
            &["currentCommunicationPoint", "is not the FMU's time"],
        );
    }
    assert_eq!(inst.snapshot(), before);
    assert_eq!(
        inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime).1,
        1e12
    );
    assert_eq!(inst.do_step(1e12, 1e-3), OK);
    // Round-off of a host that counts time differently (10 × 0.1 vs 1.0) is accepted.
    let mut inst = Instance::initialized("round-off", 2.0, &[]);
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(inst.do_step(t, 0.1), OK);
        t += 0.1;
    }
    assert_ne!(t, 1.0);
    assert_eq!(inst.do_step(1.0, 0.1), OK, "{}", inst.log.dump());
}

// ---------------------------------------------------------------------------------------------
// Physics abuse: absurd drives and step sizes give fmi2OK, fmi2Warning or fmi2Discard with the
// state kept, never garbage (issue 7).
// ---------------------------------------------------------------------------------------------

#[test]
fn physics_abuse_gives_ok_warning_or_discard_with_the_state_kept() {
    physics_abuse(|name| Instance::initialized(name, 1e9, &[]));
}
