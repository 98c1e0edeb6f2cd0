//! The checks of the contract suite. Each takes the FMU under test (and what it needs besides)
//! and panics with a message naming the function, the argument and the log on a violation.

use std::ptr;

use fmi_sys::fmi2::*;

use crate::{Fmu, Instance, Value, VariableType};

const OK: fmi2Status = fmi2Status_fmi2OK;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// The communication step of the suite's runs: the FMU's DefaultExperiment step (1 ms if none).
pub fn step_size(fmu: &Fmu) -> f64 {
    fmu.description.step_size.unwrap_or(1e-3)
}

/// Sets every input for communication step `k` to a value that varies from step to step
/// (Reals around their start value, Booleans toggling every 10 steps), so that runs exercise the
/// model's dynamics; the same `k` always gives the same inputs.
pub fn drive(instance: &mut Instance<'_>, k: u32) {
    let inputs: Vec<_> = instance
        .fmu
        .description
        .variables
        .iter()
        .filter(|v| v.causality == "input")
        .cloned()
        .collect();
    for v in inputs {
        let status = match v.kind {
            VariableType::Real => {
                let start: f64 = v.start.as_deref().map_or(0.0, |s| s.parse().unwrap());
                let scale = if start == 0.0 { 1.0 } else { start };
                let value = scale * (1.0 + 0.5 * (f64::from(k) / 7.0).sin());
                instance.set_real(v.value_reference, value)
            }
            VariableType::Boolean => {
                instance.set_boolean(v.value_reference, fmi2Boolean::from((k / 10) % 2 == 1))
            }
            _ => OK,
        };
        assert_eq!(
            status,
            OK,
            "drive {} at step {k}: {}",
            v.name,
            instance.log.dump()
        );
    }
}

/// Steps `instance` from step `k0` (at `t`, the FMU's time) for `n` steps with [`drive`];
/// returns the time reached and every variable after each step.
pub fn run(instance: &mut Instance<'_>, k0: u32, mut t: f64, n: u32) -> (f64, Vec<Vec<u64>>) {
    let h = step_size(instance.fmu);
    let mut trajectory = Vec::new();
    for k in k0..k0 + n {
        drive(instance, k);
        let status = instance.do_step(t, h);
        assert!(
            status <= fmi2Status_fmi2Warning,
            "step {k} at t = {t}: {}",
            instance.log.dump()
        );
        t += h;
        trajectory.push(instance.all_values());
    }
    (t, trajectory)
}

/// Every value inside a variable's declared [min, max] is accepted by its setter before
/// initialization, and the next value outside is refused (the XML and the binary agree); NaN and
/// infinities are refused with a message naming the variable and its rule.
pub fn declared_bounds_are_accepted(fmu: &Fmu) {
    let d = &fmu.description;
    for v in d.variables.iter().filter(|v| v.settable()) {
        let vr = v.value_reference;
        let mut inside: Vec<Value> = Vec::new();
        let mut outside: Vec<Value> = Vec::new();
        match v.kind {
            VariableType::Real => {
                for bound in [v.min, v.max].into_iter().flatten() {
                    inside.push(Value::Real(bound));
                }
                if let Some(min) = v.min {
                    outside.push(Value::Real(min.next_down()));
                }
                if let Some(max) = v.max {
                    outside.push(Value::Real(max.next_up()));
                }
                if let (Some(min), Some(max)) = (v.min, v.max) {
                    inside.push(Value::Real(min + (max - min) / 3.0));
                }
            }
            VariableType::Integer => {
                let (min, max) = (v.min.map(|m| m as i32), v.max.map(|m| m as i32));
                inside.extend(min.into_iter().chain(max).map(Value::Integer));
                outside.extend(min.and_then(|m| m.checked_sub(1)).map(Value::Integer));
                outside.extend(max.and_then(|m| m.checked_add(1)).map(Value::Integer));
            }
            VariableType::Enumeration => {
                let n = d.items(v) as i32;
                inside.extend((1..=n).map(Value::Integer));
                outside.extend([Value::Integer(0), Value::Integer(n + 1)]);
            }
            VariableType::Boolean => {
                inside.extend([Value::Boolean(false), Value::Boolean(true)]);
            }
            VariableType::String => {}
        }
        for (value, expected) in inside
            .iter()
            .map(|x| (x, OK))
            .chain(outside.iter().map(|x| (x, ERROR)))
        {
            let mut i = fmu.instance("bounds", fmi2Type_fmi2CoSimulation);
            let status = match *value {
                Value::Real(x) => i.set_real(vr, x),
                Value::Integer(x) => i.set_integer(vr, x),
                Value::Boolean(x) => i.set_boolean(vr, fmi2Boolean::from(x)),
            };
            assert_eq!(
                status,
                expected,
                "{} = {value:?} (declared min {:?}, max {:?}); log:\n{}",
                v.name,
                v.min,
                v.max,
                i.log.dump()
            );
        }
        if v.kind == VariableType::Boolean {
            let mut i = fmu.instance("bounds", fmi2Type_fmi2CoSimulation);
            assert_eq!(
                i.set_boolean(vr, 2),
                ERROR,
                "{} = 2 is no fmi2Boolean",
                v.name
            );
            let rule = "fmi2True (1) or fmi2False (0)";
            i.log.assert_logged(ERROR, &[&v.name, "rejected", rule]);
        }
        if v.kind == VariableType::Real {
            // Never a NaN or an infinity, and the refusal names the variable and the rule.
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut i = fmu.instance("bounds", fmi2Type_fmi2CoSimulation);
                assert_eq!(i.set_real(vr, bad), ERROR, "{} = {bad}", v.name);
                let needle = format!("{} = {bad} rejected", v.name);
                i.log.assert_logged(ERROR, &[&needle, "finite"]);
            }
        }
    }
}

/// fmi2Instantiate refuses (NULL, with a logged reason where there is a logger) a wrong or
/// missing GUID, a NULL or empty instance name, a NULL callback struct, an unknown fmuType and
/// Model Exchange when the FMU declares none; a NULL logger is allowed (a silent instance).
pub fn instantiate_refuses_bad_arguments(fmu: &Fmu) {
    let d = &fmu.description;
    let mut wrong_guid = d.guid.clone();
    wrong_guid.insert(1, '0');
    let cs = fmi2Type_fmi2CoSimulation;
    /// What is wrong, instance name, fmuType, GUID, what the logged reason says.
    type Case<'a> = (&'a str, Option<&'a str>, fmi2Type, Option<&'a str>, &'a str);
    let mut cases: Vec<Case<'_>> = vec![
        (
            "wrong GUID",
            Some("i"),
            cs,
            Some(&wrong_guid),
            "does not match",
        ),
        ("empty GUID", Some("i"), cs, Some(""), "does not match"),
        ("NULL GUID", Some("i"), cs, None, "fmuGUID is NULL"),
        ("NULL name", None, cs, Some(&d.guid), "instanceName"),
        ("empty name", Some(""), cs, Some(&d.guid), "instanceName"),
        ("fmuType 7", Some("i"), 7, Some(&d.guid), "fmuType 7"),
    ];
    if !d.model_exchange {
        cases.push((
            "Model Exchange",
            Some("i"),
            fmi2Type_fmi2ModelExchange,
            Some(&d.guid),
            "fmuType 0",
        ));
    }
    for (what, name, fmu_type, guid, needle) in cases {
        let log = Box::<crate::LogBook>::default();
        let functions = crate::log::callbacks(&log);
        let name = name.map(|n| std::ffi::CString::new(n).unwrap());
        let guid = guid.map(|g| std::ffi::CString::new(g).unwrap());
        // SAFETY: every pointer is NULL or valid for the call.
        let c = unsafe {
            (fmu.lib.instantiate)(
                name.as_ref().map_or(ptr::null(), |n| n.as_ptr()),
                fmu_type,
                guid.as_ref().map_or(ptr::null(), |g| g.as_ptr()),
                ptr::null(),
                &functions,
                0,
                0,
            )
        };
        assert!(c.is_null(), "{what}: an instance was created");
        log.assert_logged(ERROR, &["fmi2Instantiate", needle]);
    }
    let guid = std::ffi::CString::new(d.guid.as_str()).unwrap();
    // SAFETY: NULL callback struct: refused without a logger to report through.
    let c = unsafe {
        (fmu.lib.instantiate)(
            c"i".as_ptr(),
            cs,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            0,
        )
    };
    assert!(
        c.is_null(),
        "NULL callback functions: an instance was created"
    );
    let mut silent = fmu.instantiate("silent", cs, &d.guid, false);
    assert!(!silent.c.is_null(), "a NULL logger is allowed");
    assert_eq!(silent.enter_init(), OK);
    assert_eq!(
        silent.do_step(0.0, 1e-3),
        ERROR,
        "a refused call without a logger"
    );
}

/// Two pages, the second inaccessible: a pointer to the last `len` bytes of the first page is a
/// "handle" whose every byte beyond `len` faults when read.
struct GuardedBytes {
    base: *mut libc::c_void,
    page: usize,
}

impl GuardedBytes {
    fn new() -> GuardedBytes {
        // SAFETY: sysconf has no preconditions.
        let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) } as usize;
        // SAFETY: an anonymous private mapping of two pages; checked below.
        let base = unsafe {
            libc::mmap(
                ptr::null_mut(),
                2 * page,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
                -1,
                0,
            )
        };
        assert_ne!(base, libc::MAP_FAILED);
        // SAFETY: the second page lies inside the mapping just made.
        let protected = unsafe { libc::mprotect(base.cast::<u8>().add(page).cast(), page, 0) };
        assert_eq!(protected, 0);
        GuardedBytes { base, page }
    }

    /// A pointer to the last 8 bytes before the guard page, holding `tag`.
    fn last_word(&self, tag: u64) -> *mut libc::c_void {
        // SAFETY: page - 8 .. page lies in the accessible first page.
        unsafe {
            let p = self.base.cast::<u8>().add(self.page - 8);
            p.cast::<u64>().write_unaligned(tag);
            p.cast()
        }
    }
}

impl Drop for GuardedBytes {
    fn drop(&mut self) {
        // SAFETY: the mapping made in `new`.
        unsafe { libc::munmap(self.base, 2 * self.page) };
    }
}

/// Calls every fmi2 function that takes a component with `c`, harmless arguments otherwise;
/// returns (function, status) for those that return a status.
///
/// # Safety
/// `c` may be anything: the point is that the FMU refuses what is not its own.
unsafe fn call_everything(fmu: &Fmu, c: fmi2Component) -> Vec<(&'static str, fmi2Status)> {
    let l = fmu.lib;
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    let mut real = 0.0;
    let mut integer = 0;
    let mut boolean = 0;
    let mut string: fmi2String = ptr::null();
    let mut status = 0;
    let mut flags = [0; 2];
    let mut info = fmi2EventInfo {
        newDiscreteStatesNeeded: 0,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    let (vrs, reals, ints) = (ptr::null(), ptr::null(), ptr::null());
    let (bools, strings, names) = (ptr::null(), ptr::null(), ptr::null());
    let (out_reals, out_ints) = (ptr::null_mut(), ptr::null_mut());
    let (out_bools, out_strings, bytes) = (ptr::null_mut(), ptr::null_mut(), ptr::null_mut());
    // SAFETY: every pointer argument is NULL with a count of 0, or points to a live local.
    unsafe {
        vec![
            ("fmi2SetDebugLogging", (l.set_debug_logging)(c, 1, 0, names)),
            (
                "fmi2SetupExperiment",
                (l.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
            ),
            (
                "fmi2EnterInitializationMode",
                (l.enter_initialization_mode)(c),
            ),
            (
                "fmi2ExitInitializationMode",
                (l.exit_initialization_mode)(c),
            ),
            ("fmi2GetReal", (l.get_real)(c, vrs, 0, out_reals)),
            ("fmi2GetInteger", (l.get_integer)(c, vrs, 0, out_ints)),
            ("fmi2GetBoolean", (l.get_boolean)(c, vrs, 0, out_bools)),
            ("fmi2GetString", (l.get_string)(c, vrs, 0, out_strings)),
            ("fmi2SetReal", (l.set_real)(c, vrs, 0, reals)),
            ("fmi2SetInteger", (l.set_integer)(c, vrs, 0, ints)),
            ("fmi2SetBoolean", (l.set_boolean)(c, vrs, 0, bools)),
            ("fmi2SetString", (l.set_string)(c, vrs, 0, strings)),
            ("fmi2GetFMUstate", (l.get_fmu_state)(c, &mut state)),
            ("fmi2SetFMUstate", (l.set_fmu_state)(c, ptr::null_mut())),
            ("fmi2FreeFMUstate", (l.free_fmu_state)(c, &mut state)),
            (
                "fmi2SerializedFMUstateSize",
                (l.serialized_fmu_state_size)(c, ptr::null_mut(), &mut size),
            ),
            (
                "fmi2SerializeFMUstate",
                (l.serialize_fmu_state)(c, ptr::null_mut(), bytes, 0),
            ),
            (
                "fmi2DeSerializeFMUstate",
                (l.de_serialize_fmu_state)(c, bytes, 0, &mut state),
            ),
            (
                "fmi2GetDirectionalDerivative",
                (l.get_directional_derivative)(c, vrs, 0, vrs, 0, reals, out_reals),
            ),
            (
                "fmi2SetRealInputDerivatives",
                (l.set_real_input_derivatives)(c, vrs, 0, ints, reals),
            ),
            (
                "fmi2GetRealOutputDerivatives",
                (l.get_real_output_derivatives)(c, vrs, 0, ints, out_reals),
            ),
            ("fmi2DoStep", (l.do_step)(c, 0.0, 1e-3, 0)),
            ("fmi2CancelStep", (l.cancel_step)(c)),
            (
                "fmi2GetStatus",
                (l.get_status)(c, fmi2StatusKind_fmi2DoStepStatus, &mut status),
            ),
            (
                "fmi2GetRealStatus",
                (l.get_real_status)(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut real),
            ),
            (
                "fmi2GetIntegerStatus",
                (l.get_integer_status)(c, fmi2StatusKind_fmi2DoStepStatus, &mut integer),
            ),
            (
                "fmi2GetBooleanStatus",
                (l.get_boolean_status)(c, fmi2StatusKind_fmi2Terminated, &mut boolean),
            ),
            (
                "fmi2GetStringStatus",
                (l.get_string_status)(c, fmi2StatusKind_fmi2PendingStatus, &mut string),
            ),
            ("fmi2EnterEventMode", (l.enter_event_mode)(c)),
            (
                "fmi2NewDiscreteStates",
                (l.new_discrete_states)(c, &mut info),
            ),
            (
                "fmi2EnterContinuousTimeMode",
                (l.enter_continuous_time_mode)(c),
            ),
            (
                "fmi2CompletedIntegratorStep",
                (l.completed_integrator_step)(c, 0, &mut flags[0], &mut flags[1]),
            ),
            ("fmi2SetTime", (l.set_time)(c, 0.0)),
            (
                "fmi2SetContinuousStates",
                (l.set_continuous_states)(c, reals, 0),
            ),
            ("fmi2GetDerivatives", (l.get_derivatives)(c, out_reals, 0)),
            (
                "fmi2GetEventIndicators",
                (l.get_event_indicators)(c, out_reals, 0),
            ),
            (
                "fmi2GetContinuousStates",
                (l.get_continuous_states)(c, out_reals, 0),
            ),
            (
                "fmi2GetNominalsOfContinuousStates",
                (l.get_nominals_of_continuous_states)(c, out_reals, 0),
            ),
            ("fmi2Terminate", (l.terminate)(c)),
            ("fmi2Reset", (l.reset)(c)),
        ]
    }
}

/// Handles the FMU did not make are refused (fmi2Error) after reading no more than the 8 bytes of
/// the tag at their start: a component or FMU state of `other` (another FMU of the workspace),
/// and stray 8-byte objects right before an inaccessible page (a read past them would fault).
/// The other FMU's own instance and state keep working.
pub fn foreign_and_stray_handles_are_refused(fmu: &Fmu, other: &Fmu) {
    let guard = GuardedBytes::new();
    let mut theirs = other.initialized("theirs", &[]);
    // The first word of the other FMU's component: its tag, if the layout has one there.
    // SAFETY: a live component of at least 8 bytes.
    let their_tag = unsafe { theirs.c.cast::<u64>().read_unaligned() };
    for tag in [their_tag, 0, u64::MAX, 0x5a5a_5a5a_5a5a_5a5a] {
        let stray = guard.last_word(tag);
        // SAFETY: the FMU must refuse the stray pointer reading at most its 8 bytes.
        for (function, status) in unsafe { call_everything(fmu, stray) } {
            assert_eq!(
                status, ERROR,
                "{function} with a stray component (tag {tag:#x})"
            );
        }
        // SAFETY: as above; fmi2FreeInstance returns nothing, it must not crash.
        unsafe { (fmu.lib.free_instance)(stray) };
        let mut mine = fmu.initialized("mine", &[]);
        assert_eq!(
            mine.set_state(stray),
            ERROR,
            "a stray FMU state (tag {tag:#x})"
        );
        let mut stray_state = stray;
        assert_eq!(
            mine.free_state(&mut stray_state),
            ERROR,
            "free of a stray FMU state"
        );
        let mut size = 0usize;
        // SAFETY: a live instance and a stray state pointer to be refused.
        let status = unsafe { (fmu.lib.serialized_fmu_state_size)(mine.c, stray, &mut size) };
        assert_eq!(status, ERROR, "size of a stray FMU state");
    }
    // The other FMU's real handles.
    // SAFETY: theirs.c is a live component of another library, to be refused.
    for (function, status) in unsafe { call_everything(fmu, theirs.c) } {
        assert_eq!(
            status, ERROR,
            "{function} with {}'s component",
            other.description.model_identifier
        );
    }
    // SAFETY: as above; must be refused without freeing it.
    unsafe { (fmu.lib.free_instance)(theirs.c) };
    let (status, mut their_state) = theirs.get_state();
    assert_eq!(status, OK);
    let mut mine = fmu.initialized("mine", &[]);
    assert_eq!(mine.set_state(their_state), ERROR, "another FMU's state");
    let mut copy = their_state;
    assert_eq!(
        mine.free_state(&mut copy),
        ERROR,
        "free of another FMU's state"
    );
    // Theirs still works: its state, its steps.
    assert_eq!(theirs.set_state(their_state), OK, "{}", theirs.log.dump());
    assert_eq!(
        theirs.do_step(0.0, step_size(other)),
        OK,
        "{}",
        theirs.log.dump()
    );
    assert_eq!(theirs.free_state(&mut their_state), OK);
}

/// An FMU state taken mid-run, serialized and deserialized into a fresh instance, gives the same
/// outputs bit for bit then and over the 50 following steps as the uninterrupted run; restoring
/// the unserialized state into the original instance does too.
pub fn fmu_state_round_trip(fmu: &Fmu, parameters: &[(&str, Value)]) {
    if !fmu.description.can_serialize_state {
        return;
    }
    let mut a = fmu.initialized("original", parameters);
    let (t_mid, _) = run(&mut a, 0, 0.0, 200);
    let (status, mut state) = a.get_state();
    assert_eq!(status, OK, "{}", a.log.dump());
    let bytes = a.serialize(state);
    let now = a.all_values();
    let (_, later) = run(&mut a, 200, t_mid, 50);

    let mut b = fmu.instance("fresh", fmi2Type_fmi2CoSimulation);
    let (status, mut restored) = b.deserialize(&bytes);
    assert_eq!(status, OK, "{}", b.log.dump());
    assert_eq!(b.set_state(restored), OK, "{}", b.log.dump());
    assert_eq!(
        b.all_values(),
        now,
        "every variable right after the restore"
    );
    let (_, b_later) = run(&mut b, 200, t_mid, 50);
    assert_eq!(
        b_later, later,
        "every variable over the 50 steps after the restore"
    );

    assert_eq!(a.set_state(state), OK);
    assert_eq!(a.all_values(), now);
    let (_, again) = run(&mut a, 200, t_mid, 50);
    assert_eq!(
        again, later,
        "after fmi2SetFMUstate into the original instance"
    );
    assert_eq!(a.free_state(&mut state), OK);
    assert_eq!(b.free_state(&mut restored), OK);
    assert!(state.is_null() && restored.is_null());
}

/// Hosts that start at a large time (a Unix-epoch start time, 1.7e9 s, or 1e12 s) and compute
/// each communication point as t0 + n·h, passing the fixed step size h = 1 ms, step 1000 times
/// up to a stopTime of t0 + 1000·h: the FMU's time check allows for the rounding of
/// an f64 at that magnitude. A step that starts 500 s away from the FMU's time at 1e12 s (issue
/// 7's defect 4) is still refused and loses nothing.
pub fn large_start_times_step_contiguously(fmu: &Fmu, parameters: &[(&str, Value)]) {
    let h = 1e-3;
    for t0 in [1.7e9, 1e12] {
        let n = 1000;
        let mut i = fmu.instance("large start", fmi2Type_fmi2CoSimulation);
        assert_eq!(
            i.setup(t0, Some(t0 + f64::from(n) * h)),
            OK,
            "{}",
            i.log.dump()
        );
        for (name, value) in parameters {
            assert_eq!(i.set_value(name, *value), OK, "{}", i.log.dump());
        }
        assert_eq!(i.enter_init(), OK, "{}", i.log.dump());
        assert!(i.exit_init() <= fmi2Status_fmi2Warning, "{}", i.log.dump());
        for k in 0..n {
            let t = t0 + f64::from(k) * h;
            let status = i.do_step(t, h);
            assert!(
                status <= fmi2Status_fmi2Warning,
                "t0 = {t0}: step {k} at {t} s refused: {}",
                i.log.dump()
            );
        }
        if t0 == 1e12 {
            let before = i.all_values();
            let t = t0 + f64::from(n) * h;
            let mut j = fmu.instance("jump", fmi2Type_fmi2CoSimulation);
            assert_eq!(j.setup(t0, None), OK);
            assert_eq!(j.enter_init(), OK);
            assert!(j.exit_init() <= fmi2Status_fmi2Warning);
            assert_eq!(
                j.do_step(t0 + 500.0, h),
                ERROR,
                "a step 500 s ahead at 1e12 s"
            );
            assert_eq!(
                i.do_step(t + 500.0, h),
                ERROR,
                "a step 500 s ahead at 1e12 s"
            );
            assert_eq!(i.all_values(), before, "the refused step lost nothing");
        }
    }
}

/// A huge communication step (1e4 s, 1e300 s) after a few ordinary steps returns within
/// [`crate::random::CALL_LIMIT`] and is either refused or discarded with every variable kept, or
/// accepted with every Real variable finite and within its declared [min, max] (a fixed-substep
/// explicit method that returned fmi2OK with x = -19999 after DoStep(0, 1e4) is caught here).
pub fn huge_steps_return_promptly_and_stay_bounded(
    fmu: &'static Fmu,
    parameters: &'static [(&'static str, Value)],
) {
    for huge in [1e4, 1e300] {
        let (sender, receiver) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut i = fmu.initialized("huge step", parameters);
            let (t, _) = run(&mut i, 0, 0.0, 5);
            let before = i.all_values();
            let status = i.do_step(t, huge);
            let _ = sender.send((status, before, i.all_values(), i.log.dump()));
        });
        let (status, before, after, log) = receiver
            .recv_timeout(crate::random::CALL_LIMIT)
            .unwrap_or_else(|_| {
                panic!(
                    "fmi2DoStep(h = {huge:e}) did not return within {:?}",
                    crate::random::CALL_LIMIT
                )
            });
        if status > fmi2Status_fmi2Warning {
            assert_eq!(
                after, before,
                "h = {huge:e}: status {status} changed the variables"
            );
            continue;
        }
        let variables = &fmu.description.variables;
        for (v, bits) in variables.iter().zip(&after) {
            if v.kind != VariableType::Real {
                continue;
            }
            let x = f64::from_bits(*bits);
            let inside = x.is_finite()
                && v.min.is_none_or(|min| x >= min)
                && v.max.is_none_or(|max| x <= max);
            assert!(
                inside,
                "fmi2DoStep(h = {huge:e}) returned {status} with {} = {x} (declared [{:?}, {:?}]); \
                 log:\n{log}",
                v.name, v.min, v.max
            );
        }
    }
}

/// Independent instances on four threads, each running the suite's drive, produce bit for bit
/// the trajectory of the same run alone on this thread (no shared state between instances).
pub fn independent_instances_on_threads(fmu: &Fmu, parameters: &[(&str, Value)]) {
    let alone = run(&mut fmu.initialized("alone", parameters), 0, 0.0, 100).1;
    std::thread::scope(|scope| {
        let runs: Vec<_> = (0..4)
            .map(|i| {
                scope.spawn(move || {
                    let mut instance = fmu.initialized(&format!("thread {i}"), parameters);
                    run(&mut instance, 0, 0.0, 100).1
                })
            })
            .collect();
        for (i, handle) in runs.into_iter().enumerate() {
            assert!(
                handle.join().unwrap() == alone,
                "thread {i} differs from the run alone"
            );
        }
    });
}

/// Runs the ignored test `name` of this test executable in a process of its own (for
/// measurements of the whole process, such as its resident memory).
pub fn in_own_process(name: &str) {
    let exe = std::env::current_exe().expect("current_exe");
    let output = std::process::Command::new(exe)
        .args([
            name,
            "--exact",
            "--ignored",
            "--test-threads=1",
            "--nocapture",
        ])
        .output()
        .expect("run the test executable");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    println!("{text}");
    assert!(
        output.status.success(),
        "{name} failed in its own process:\n{text}"
    );
    assert!(text.contains("1 passed"), "{name} did not run:\n{text}");
}

/// Resident set size of this process, bytes (Linux /proc/self/statm).
pub fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    // SAFETY: sysconf has no preconditions.
    pages * unsafe { libc::sysconf(libc::_SC_PAGESIZE) } as u64
}

/// fmi2FreeInstance frees the FMU states the host did not free (FMI 2.0 §2.1.5: it frees all
/// the memory the instance allocated): 50,000 instances that each make two FMU states and are
/// freed without fmi2FreeFMUstate leave the resident memory within 2 MiB (a leak of even 40
/// bytes per state would add 4 MB). Meant to run in its own process ([`in_own_process`]).
pub fn fmu_states_are_freed_with_their_instance(fmu: &Fmu) {
    let churn = |n: u32| {
        for _ in 0..n {
            let i = fmu.instance("churn", fmi2Type_fmi2CoSimulation);
            for _ in 0..2 {
                let (status, _) = i.get_state();
                assert_eq!(status, OK);
            }
        }
    };
    churn(2_000);
    let before = resident_bytes();
    churn(50_000);
    let after = resident_bytes();
    let growth = after.saturating_sub(before);
    println!(
        "{}: RSS {before} -> {after} bytes over 50,000 instances with 2 unfreed FMU states each",
        fmu.description.model_identifier
    );
    assert!(
        growth < 2 << 20,
        "RSS grew by {growth} bytes: FMU states leak at fmi2FreeInstance"
    );
}
