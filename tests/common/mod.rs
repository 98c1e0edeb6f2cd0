//! Shared helpers of the eye's C-ABI integration tests: `libeye.so` loaded with the contract
//! suite's loader (fmi-contract: dlopen, every fmi2* symbol), and an instance wrapped together
//! with the suite's logger callback that records every message the FMU sends.
//!
//! Nothing here calls the FMU's Rust code: only the GUID string and the variable table of the
//! `eye` crate are read (to instantiate and to enumerate value references).

#![allow(dead_code)]

use std::ffi::CString;
use std::path::PathBuf;
use std::ptr;

/// The recording logger of the workspace's contract suite (fmi-contract).
pub use fmi_contract::log::{LogBook, callbacks};
pub use fmi_sys::fmi2::*;

/// Value references of `src/variables.rs`.
pub mod vr {
    pub const THETA: u32 = 1;
    pub const THETA_DOT: u32 = 2;
    pub const F_T1: u32 = 3;
    pub const F_T2: u32 = 4;
    pub const A1: u32 = 5;
    pub const A2: u32 = 6;
    pub const N1: u32 = 10;
    pub const N2: u32 = 11;
    pub const S1: u32 = 20;
    pub const S1_DOT: u32 = 21;
    pub const S2: u32 = 22;
    pub const S2_DOT: u32 = 23;
    pub const T0: u32 = 30;
    pub const J: u32 = 100;
    pub const B: u32 = 101;
    pub const M: u32 = 104;
    pub const PE_C: u32 = 108;
    pub const N0: u32 = 113;
    pub const S0: u32 = 114;
    pub const TAU1_ACT: u32 = 115;
    pub const TAU1_DEACT: u32 = 116;
    pub const TAU2_ACT: u32 = 117;
    pub const TAU2_DEACT: u32 = 118;
    pub const THETA_MAX: u32 = 119;
    pub const RK4_SUBSTEP: u32 = 120;
    /// The ten states in the order of model.md §2 (z1..z10) as exposed by the FMU.
    pub const STATES: [u32; 10] = [THETA, THETA_DOT, S1, S1_DOT, S2, S2_DOT, F_T1, F_T2, A1, A2];
}

/// Every fmi2* function of the loaded library (Model Exchange included).
pub type Api = fmi_contract::Library;

/// Path of `libeye.so` built for this test run (see [`fmi_contract::library_path`]).
pub fn library_path() -> PathBuf {
    fmi_contract::library_path("eye")
}

/// The library, loaded once per test process.
pub fn api() -> &'static Api {
    Api::open(&library_path())
}

/// The GUID of this build (read from the crate's variable table, as a host reads it from
/// modelDescription.xml).
pub fn guid() -> &'static str {
    eye::variables::GUID
}

/// Arguments of fmi2Instantiate, to vary one at a time.
pub struct InstantiateArgs<'a> {
    pub name: Option<&'a str>,
    pub fmu_type: fmi2Type,
    pub guid: Option<&'a str>,
    pub logging_on: bool,
    /// Pass a callback struct (false: functions = NULL).
    pub with_functions: bool,
    /// Install the logger in the callback struct (false: logger = NULL).
    pub with_logger: bool,
}

impl Default for InstantiateArgs<'_> {
    fn default() -> Self {
        InstantiateArgs {
            name: Some("eye"),
            fmu_type: fmi2Type_fmi2CoSimulation,
            guid: Some(guid()),
            logging_on: false,
            with_functions: true,
            with_logger: true,
        }
    }
}

/// Calls fmi2Instantiate; returns the raw component (possibly NULL) and the log book.
pub fn instantiate_raw(args: &InstantiateArgs<'_>) -> (fmi2Component, Box<LogBook>) {
    let book = Box::<LogBook>::default();
    let name = args.name.map(|n| CString::new(n).unwrap());
    let guid = args.guid.map(|g| CString::new(g).unwrap());
    let resources = CString::new(format!(
        "file://{}/",
        api().path.parent().unwrap().display()
    ))
    .unwrap();
    let mut functions = callbacks(&book);
    if !args.with_logger {
        functions.logger = None;
    }
    let functions_ptr = if args.with_functions {
        ptr::from_ref(&functions)
    } else {
        ptr::null()
    };
    // SAFETY: every pointer is NULL or valid for the call; the FMU copies what it keeps.
    let c = unsafe {
        (api().instantiate)(
            name.as_ref().map_or(ptr::null(), |n| n.as_ptr()),
            args.fmu_type,
            guid.as_ref().map_or(ptr::null(), |g| g.as_ptr()),
            resources.as_ptr(),
            functions_ptr,
            0,
            fmi2Boolean::from(args.logging_on),
        )
    };
    (c, book)
}

/// One FMU instance with its log; freed on drop.
pub struct Instance {
    pub c: fmi2Component,
    /// Boxed so that its address (the componentEnvironment) is stable; dropped after the
    /// instance is freed.
    pub log: Box<LogBook>,
}

// SAFETY: FMI 2.0 allows an instance to be used from any thread as long as its functions are not
// called concurrently; `&mut self` on every state-changing method and the absence of `Sync`
// enforce that. The log book is a Mutex.
unsafe impl Send for Instance {}

/// The result of fmi2GetReal: status and the values array after the call.
pub type Values = (fmi2Status, Vec<f64>);

/// Sentinel written into arrays before a get, to detect entries the FMU did not write.
pub const UNWRITTEN: f64 = -12345.678;

impl Instance {
    /// A co-simulation instance named `name`, debug logging as given. Panics on NULL.
    pub fn new(name: &str, logging_on: bool) -> Instance {
        let (c, log) = instantiate_raw(&InstantiateArgs {
            name: Some(name),
            logging_on,
            ..Default::default()
        });
        assert!(
            !c.is_null(),
            "fmi2Instantiate returned NULL; log:\n{}",
            log.dump()
        );
        Instance { c, log }
    }

    /// Instantiated, experiment set up on [0, stop], parameters and inputs `set` applied before
    /// initialization, initialized; asserts every status.
    pub fn initialized(name: &str, stop: f64, set: &[(u32, f64)]) -> Instance {
        let mut inst = Instance::new(name, false);
        assert_eq!(inst.setup(0.0, Some(stop)), fmi2Status_fmi2OK);
        assert_eq!(inst.set(set), fmi2Status_fmi2OK, "{}", inst.log.dump());
        assert_eq!(inst.enter_init(), fmi2Status_fmi2OK);
        assert_eq!(inst.exit_init(), fmi2Status_fmi2OK, "{}", inst.log.dump());
        inst
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let pointers: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; `pointers` holds `len` valid strings.
        unsafe {
            (api().set_debug_logging)(
                self.c,
                fmi2Boolean::from(on),
                pointers.len(),
                if pointers.is_empty() {
                    ptr::null()
                } else {
                    pointers.as_ptr()
                },
            )
        }
    }

    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: live instance.
        unsafe {
            (api().setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                fmi2Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_init(&mut self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (api().enter_initialization_mode)(self.c) }
    }

    pub fn exit_init(&mut self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (api().exit_initialization_mode)(self.c) }
    }

    pub fn terminate(&mut self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (api().terminate)(self.c) }
    }

    pub fn reset(&mut self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (api().reset)(self.c) }
    }

    /// fmi2GetReal of `vrs`; the array is pre-filled with [`UNWRITTEN`].
    pub fn get_real(&self, vrs: &[u32]) -> Values {
        let mut values = vec![UNWRITTEN; vrs.len()];
        // SAFETY: live instance; both arrays hold vrs.len() elements.
        let status =
            unsafe { (api().get_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        (status, values)
    }

    /// Values of `vrs`, asserting fmi2OK.
    pub fn get(&self, vrs: &[u32]) -> Vec<f64> {
        let (status, values) = self.get_real(vrs);
        assert_eq!(
            status,
            fmi2Status_fmi2OK,
            "fmi2GetReal({vrs:?}); log:\n{}",
            self.log.dump()
        );
        values
    }

    /// Value of one variable, asserting fmi2OK.
    pub fn get1(&self, vr: u32) -> f64 {
        self.get(&[vr])[0]
    }

    /// fmi2SetReal of (vr, value) pairs in one call.
    pub fn set(&mut self, pairs: &[(u32, f64)]) -> fmi2Status {
        let vrs: Vec<u32> = pairs.iter().map(|p| p.0).collect();
        let values: Vec<f64> = pairs.iter().map(|p| p.1).collect();
        // SAFETY: live instance; both arrays hold pairs.len() elements.
        unsafe { (api().set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (api().do_step)(self.c, t, h, 1) }
    }

    pub fn real_status(&self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut value = UNWRITTEN;
        // SAFETY: live instance; value is writable.
        let status = unsafe { (api().get_real_status)(self.c, kind, &mut value) };
        (status, value)
    }

    pub fn boolean_status(&self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Boolean) {
        let mut value: fmi2Boolean = -7;
        // SAFETY: live instance; value is writable.
        let status = unsafe { (api().get_boolean_status)(self.c, kind, &mut value) };
        (status, value)
    }

    /// Every Real variable of the table, in table order.
    pub fn snapshot(&self) -> Vec<f64> {
        self.get(&all_value_references())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: live instance, freed exactly once.
            unsafe { (api().free_instance)(self.c) };
            self.c = ptr::null_mut();
        }
    }
}

/// The start value of a Real variable of the eye's table.
pub fn real_start(variable: &fmi2::Variable<eye::Plant>) -> Option<f64> {
    match variable.start {
        Some(fmi2::Value::Real(start)) => Some(start),
        _ => None,
    }
}

/// Every Real variable's value reference in the variable table, in document order.
pub fn all_value_references() -> Vec<u32> {
    eye::variables::VARIABLES
        .iter()
        .filter(|v| v.scalar_type == fmi2::ScalarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

/// Bitwise equality of two arrays of reals (so that -0.0 != 0.0 and NaN == NaN of same bits).
pub fn assert_bits_eq(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(
            x.to_bits(),
            y.to_bits(),
            "{what}: element {i} differs: {x:e} vs {y:e}"
        );
    }
}

/// The seed's pulse-step controller of model.md §4.2 for a saccade of `amplitude` deg towards
/// muscle 1, onset at 0, as (N1, N2) over the communication step starting at `ms` milliseconds
/// (1 ms steps). Agonist pulse 55 + 11A for 10 + A ms, then 20.6 + 2.35A; antagonist 0.5 for
/// 16 + A ms, then 20.6 − 0.74A.
pub fn pulse_step(amplitude: f64, ms: u32) -> (f64, f64) {
    let pulse_ms = 10.0 + amplitude;
    let pause_ms = pulse_ms + 6.0;
    let t = f64::from(ms);
    let n1 = if t < pulse_ms {
        55.0 + 11.0 * amplitude
    } else {
        20.6 + 2.35 * amplitude
    };
    let n2 = if t < pause_ms {
        0.5
    } else {
        20.6 - 0.74 * amplitude
    };
    (n1, n2)
}

/// The negative-tendon-force scenario (model.md §2, forces are not clamped): the pulse-step of
/// `amplitude`, then all drive cut at 150 ms.
pub fn pulse_step_then_drive_cut(amplitude: f64, ms: u32) -> (f64, f64) {
    if ms < 150 {
        pulse_step(amplitude, ms)
    } else {
        (0.0, 0.0)
    }
}

/// The committed modelDescription.xml of the FMU (kept in sync with the binary by
/// tests/model_description.rs).
pub fn model_description() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/eye.xml");
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The boolean value of a capability attribute of the CoSimulation element (FMI 2.0 default
/// false when absent).
pub fn capability(name: &str) -> bool {
    let xml = model_description();
    let co_simulation = &xml[xml.find("<CoSimulation").expect("CoSimulation element")..];
    let element = &co_simulation[..co_simulation.find('>').unwrap()];
    let key = format!("{name}=\"");
    match element.find(&key) {
        Some(i) => element[i + key.len()..].starts_with("true"),
        None => false,
    }
}

/// Whether modelDescription.xml declares a ModelExchange element.
pub fn has_model_exchange() -> bool {
    model_description().contains("<ModelExchange")
}

// ---------------------------------------------------------------------------------------------
// Model Exchange (added for tests/abi_model_exchange.rs and tests/abi_fmu_state.rs).
// ---------------------------------------------------------------------------------------------

/// The Model Exchange functions: the same [`Api`] (it holds both interfaces' functions).
pub fn me_api() -> &'static Api {
    api()
}

/// A Model Exchange instance named `name` (not set up). Panics on NULL.
pub fn instance_me(name: &str) -> Instance {
    let (c, log) = instantiate_raw(&InstantiateArgs {
        name: Some(name),
        fmu_type: fmi2Type_fmi2ModelExchange,
        ..Default::default()
    });
    assert!(
        !c.is_null(),
        "fmi2Instantiate(fmi2ModelExchange) returned NULL; log:\n{}",
        log.dump()
    );
    Instance { c, log }
}

/// A Model Exchange instance set up on [0, stop], `set` applied before initialization,
/// initialized (now in event mode); asserts every status.
pub fn initialized_me(name: &str, stop: f64, set: &[(u32, f64)]) -> Instance {
    let mut inst = instance_me(name);
    assert_eq!(inst.setup(0.0, Some(stop)), fmi2Status_fmi2OK);
    assert_eq!(inst.set(set), fmi2Status_fmi2OK, "{}", inst.log.dump());
    assert_eq!(inst.enter_init(), fmi2Status_fmi2OK);
    assert_eq!(inst.exit_init(), fmi2Status_fmi2OK, "{}", inst.log.dump());
    inst
}

/// fmi2SetContinuousStates of `x` (its length is nx).
pub fn me_set_states(inst: &mut Instance, x: &[f64]) -> fmi2Status {
    // SAFETY: live instance; x holds x.len() values.
    unsafe { (me_api().set_continuous_states)(inst.c, x.as_ptr(), x.len()) }
}

/// fmi2GetContinuousStates with nx = `n`; the array is pre-filled with [`UNWRITTEN`].
pub fn me_get_states(inst: &Instance, n: usize) -> Values {
    let mut x = vec![UNWRITTEN; n];
    // SAFETY: live instance; x holds n values.
    let status = unsafe { (me_api().get_continuous_states)(inst.c, x.as_mut_ptr(), n) };
    (status, x)
}

/// fmi2GetDerivatives with nx = `n`; the array is pre-filled with [`UNWRITTEN`].
pub fn me_get_derivatives(inst: &Instance, n: usize) -> Values {
    let mut dx = vec![UNWRITTEN; n];
    // SAFETY: live instance; dx holds n values.
    let status = unsafe { (me_api().get_derivatives)(inst.c, dx.as_mut_ptr(), n) };
    (status, dx)
}

/// fmi2GetDirectionalDerivative; the result array is pre-filled with [`UNWRITTEN`].
pub fn directional_derivative(
    inst: &Instance,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
) -> Values {
    assert_eq!(knowns.len(), seed.len());
    let mut out = vec![UNWRITTEN; unknowns.len()];
    // SAFETY: live instance; every array holds the number of elements passed with it.
    let status = unsafe {
        (api().get_directional_derivative)(
            inst.c,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    (status, out)
}

/// Physics abuse (issue 7): absurd drives (1e6, 1e12 and -1e6 gf), drives alternating 0/300 gf
/// every step, steps of 1e-9 s and one of 10 s, on instances that `initialized` makes (one per
/// case, initialized, stop time far away). Every step must give fmi2OK or fmi2Warning with
/// finite outputs, or fmi2Discard with the state and the time kept; never anything else.
pub fn physics_abuse(initialized: impl Fn(&str) -> Instance) {
    const OK: fmi2Status = fmi2Status_fmi2OK;
    const WARNING: fmi2Status = fmi2Status_fmi2Warning;
    const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
    type Drive = fn(u32) -> (f64, f64);
    let cases: [(&str, Drive, f64, u32); 7] = [
        ("drive 1e6 gf", |_| (1e6, 20.6), 1e-3, 30),
        ("drive 1e12 gf", |_| (1e12, 1e12), 1e-3, 30),
        (
            "drives alternating 0/300 gf every step",
            |k| {
                if k % 2 == 0 {
                    (0.0, 300.0)
                } else {
                    (300.0, 0.0)
                }
            },
            1e-3,
            300,
        ),
        ("steps of 1e-9 s", |k| pulse_step(10.0, k), 1e-9, 300),
        (
            "one step of 10 s at the 10 deg pulse",
            |_| (165.0, 20.6),
            10.0,
            1,
        ),
        (
            "one step of 10 s at the 10 deg step",
            |_| (44.1, 13.2),
            10.0,
            1,
        ),
        ("negative drives", |_| (-1e6, -1e6), 1e-3, 30),
    ];
    let outputs = [vr::THETA, vr::THETA_DOT, vr::F_T1, vr::F_T2, vr::A1, vr::A2];
    for (name, drive, h, steps) in cases {
        let mut inst = initialized(name);
        let mut t = 0.0;
        let mut counts = [0u32; 3];
        for k in 0..steps {
            let (n1, n2) = drive(k);
            assert_eq!(inst.set(&[(vr::N1, n1), (vr::N2, n2)]), OK, "{name}");
            let before = inst.snapshot();
            let status = inst.do_step(t, h);
            match status {
                OK | WARNING => {
                    t += h;
                    let (status, values) = inst.get_real(&outputs);
                    assert_eq!(status, OK, "{name}, step {k}: {}", inst.log.dump());
                    assert!(values.iter().all(|v| v.is_finite()), "{name}: {values:?}");
                }
                DISCARD => {
                    assert_bits_eq(&inst.snapshot(), &before, name);
                    let (_, last) = inst.real_status(fmi2StatusKind_fmi2LastSuccessfulTime);
                    assert_eq!(last, t, "{name}: the time stays at the step's start");
                }
                other => panic!(
                    "{name}, step {k}: status {other}; log:\n{}",
                    inst.log.dump()
                ),
            }
            counts[status as usize] += 1;
        }
        println!("{name}: {counts:?} (OK, Warning, Discard)");
    }
}
