//! Shared helpers of the C-ABI integration tests: load `target/<profile>/libeye.so` with
//! `dlopen`, resolve every fmi2* symbol with `dlsym`, and wrap an instance together with a
//! logger callback that records every message the FMU sends.
//!
//! Nothing here calls the FMU's Rust code: only the GUID string and the variable table of the
//! `eye` crate are read (to instantiate and to enumerate value references).

#![allow(dead_code)]

use std::ffi::{CStr, CString, c_char, c_void};
use std::path::PathBuf;
use std::ptr;
use std::sync::{Mutex, OnceLock};

pub use fmi_sys::fmi2::*;

// Calling a non-variadic Rust function through the C-variadic fmi2CallbackLogger pointer type (see
// `collect_message`) is only known to work on the SysV x86_64 and the Linux AArch64 calling
// conventions; refuse to build the tests elsewhere rather than corrupt the stack.
#[cfg(not(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
)))]
compile_error!("the ABI tests assume Linux on x86_64 or aarch64 (dlopen + variadic logger shim)");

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

/// The inner function type of an `fmi2*TYPE` alias (which is `Option<unsafe extern "C" fn ..>`).
pub trait Unwrapped {
    type Function: Copy;
}
impl<F: Copy> Unwrapped for Option<F> {
    type Function = F;
}
pub type Fun<T> = <T as Unwrapped>::Function;

/// Path of the FMU's shared library built for this test executable.
///
/// `cargo test` compiles the `eye` library once with both crate types into the test
/// executable's own directory, `target/<profile>/deps/libeye.so`. The copy in
/// `target/<profile>/libeye.so` is only refreshed by `cargo build` (cargo "uplifts" artifacts of
/// root units only), so it may be stale and is used only if the deps copy is missing.
pub fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("current_exe");
    let deps = exe
        .parent()
        .expect("test executable has no parent directory");
    let fresh = deps.join("libeye.so");
    if fresh.is_file() {
        return fresh;
    }
    let uplifted = deps
        .parent()
        .map(|profile| profile.join("libeye.so"))
        .filter(|p| p.is_file());
    match uplifted {
        Some(path) => {
            eprintln!(
                "warning: {} missing, loading {} (may be stale)",
                fresh.display(),
                path.display()
            );
            path
        }
        None => panic!(
            "libeye.so not found in {} nor in its parent: the cdylib of package `eye` must be \
             built (cargo test builds it with the rlib; is crate-type still [\"cdylib\", \"rlib\"]?)",
            deps.display()
        ),
    }
}

fn dl_error() -> String {
    // SAFETY: dlerror returns NULL or a NUL-terminated string owned by libc.
    let e = unsafe { libc::dlerror() };
    if e.is_null() {
        "unknown dl error".to_owned()
    } else {
        // SAFETY: non-NULL, NUL-terminated.
        unsafe { CStr::from_ptr(e) }.to_string_lossy().into_owned()
    }
}

/// Resolves `name` in `handle` as the function type of the alias `T`.
fn symbol<T: Unwrapped>(handle: *mut c_void, name: &str) -> Fun<T> {
    assert_eq!(
        std::mem::size_of::<Fun<T>>(),
        std::mem::size_of::<*mut c_void>()
    );
    let c_name = CString::new(name).unwrap();
    // SAFETY: handle is a live dlopen handle, c_name is NUL-terminated.
    let p = unsafe { libc::dlsym(handle, c_name.as_ptr()) };
    assert!(!p.is_null(), "symbol {name} missing: {}", dl_error());
    // SAFETY: the symbol is the FMU's implementation of the standard function `name`, whose C
    // signature is the one in fmi2FunctionTypes.h that `T` was generated from; a function pointer
    // has the size and representation of a data pointer on the supported targets (asserted above).
    unsafe { std::mem::transmute_copy::<*mut c_void, Fun<T>>(&p) }
}

macro_rules! api {
    ($($field:ident: $ty:ident = $name:literal;)*) => {
        /// Every fmi2* function of the loaded library.
        pub struct Api {
            /// Where the library was loaded from.
            pub path: PathBuf,
            $(#[doc = $name] pub $field: Fun<$ty>,)*
        }

        impl Api {
            fn load() -> Api {
                let path = library_path();
                let c_path = CString::new(path.to_str().unwrap()).unwrap();
                // SAFETY: a NUL-terminated path; the library is never unloaded (the handle is
                // leaked on purpose so that the function pointers stay valid).
                let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
                assert!(!handle.is_null(), "dlopen({}) failed: {}", path.display(), dl_error());
                Api { path, $($field: symbol::<$ty>(handle, $name),)* }
            }
        }
    };
}

api! {
    get_types_platform: fmi2GetTypesPlatformTYPE = "fmi2GetTypesPlatform";
    get_version: fmi2GetVersionTYPE = "fmi2GetVersion";
    set_debug_logging: fmi2SetDebugLoggingTYPE = "fmi2SetDebugLogging";
    instantiate: fmi2InstantiateTYPE = "fmi2Instantiate";
    free_instance: fmi2FreeInstanceTYPE = "fmi2FreeInstance";
    setup_experiment: fmi2SetupExperimentTYPE = "fmi2SetupExperiment";
    enter_initialization_mode: fmi2EnterInitializationModeTYPE = "fmi2EnterInitializationMode";
    exit_initialization_mode: fmi2ExitInitializationModeTYPE = "fmi2ExitInitializationMode";
    terminate: fmi2TerminateTYPE = "fmi2Terminate";
    reset: fmi2ResetTYPE = "fmi2Reset";
    get_real: fmi2GetRealTYPE = "fmi2GetReal";
    get_integer: fmi2GetIntegerTYPE = "fmi2GetInteger";
    get_boolean: fmi2GetBooleanTYPE = "fmi2GetBoolean";
    get_string: fmi2GetStringTYPE = "fmi2GetString";
    set_real: fmi2SetRealTYPE = "fmi2SetReal";
    set_integer: fmi2SetIntegerTYPE = "fmi2SetInteger";
    set_boolean: fmi2SetBooleanTYPE = "fmi2SetBoolean";
    set_string: fmi2SetStringTYPE = "fmi2SetString";
    get_fmu_state: fmi2GetFMUstateTYPE = "fmi2GetFMUstate";
    set_fmu_state: fmi2SetFMUstateTYPE = "fmi2SetFMUstate";
    free_fmu_state: fmi2FreeFMUstateTYPE = "fmi2FreeFMUstate";
    serialized_fmu_state_size: fmi2SerializedFMUstateSizeTYPE = "fmi2SerializedFMUstateSize";
    serialize_fmu_state: fmi2SerializeFMUstateTYPE = "fmi2SerializeFMUstate";
    de_serialize_fmu_state: fmi2DeSerializeFMUstateTYPE = "fmi2DeSerializeFMUstate";
    get_directional_derivative: fmi2GetDirectionalDerivativeTYPE = "fmi2GetDirectionalDerivative";
    set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE = "fmi2SetRealInputDerivatives";
    get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE = "fmi2GetRealOutputDerivatives";
    do_step: fmi2DoStepTYPE = "fmi2DoStep";
    cancel_step: fmi2CancelStepTYPE = "fmi2CancelStep";
    get_status: fmi2GetStatusTYPE = "fmi2GetStatus";
    get_real_status: fmi2GetRealStatusTYPE = "fmi2GetRealStatus";
    get_integer_status: fmi2GetIntegerStatusTYPE = "fmi2GetIntegerStatus";
    get_boolean_status: fmi2GetBooleanStatusTYPE = "fmi2GetBooleanStatus";
    get_string_status: fmi2GetStringStatusTYPE = "fmi2GetStringStatus";
}

/// The library, loaded once per test process.
pub fn api() -> &'static Api {
    static API: OnceLock<Api> = OnceLock::new();
    API.get_or_init(Api::load)
}

/// The GUID of this build (read from the crate's variable table, as a host reads it from
/// modelDescription.xml).
pub fn guid() -> &'static str {
    eye::variables::GUID
}

/// One message received by the logger callback.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    /// The format string the FMU passed (always "%s" for this FMU).
    pub format: String,
    /// The message text (the "%s" argument).
    pub text: String,
}

/// Messages of one instance, reached through `componentEnvironment`.
#[derive(Debug, Default)]
pub struct LogBook {
    messages: Mutex<Vec<Message>>,
}

impl LogBook {
    pub fn all(&self) -> Vec<Message> {
        self.messages.lock().unwrap().clone()
    }

    /// Removes and returns every message so far.
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }

    pub fn clear(&self) {
        self.messages.lock().unwrap().clear();
    }

    pub fn dump(&self) -> String {
        self.all()
            .iter()
            .map(|m| {
                format!(
                    "  [{}] status={} {}: {}\n",
                    m.instance, m.status, m.category, m.text
                )
            })
            .collect()
    }

    /// Messages whose status is `status` and whose text contains every needle.
    pub fn find(&self, status: fmi2Status, needles: &[&str]) -> Vec<Message> {
        self.all()
            .into_iter()
            .filter(|m| m.status == status && needles.iter().all(|n| m.text.contains(n)))
            .collect()
    }

    /// Asserts that a message of `status` containing every needle was logged, and that its
    /// category matches the status (logStatusError for fmi2Error, and so on).
    pub fn assert_logged(&self, status: fmi2Status, needles: &[&str]) {
        let found = self.find(status, needles);
        assert!(
            !found.is_empty(),
            "no message with status {status} containing {needles:?}; log:\n{}",
            self.dump()
        );
        let expected_category = [
            (fmi2Status_fmi2Warning, "logStatusWarning"),
            (fmi2Status_fmi2Discard, "logStatusDiscard"),
            (fmi2Status_fmi2Error, "logStatusError"),
        ]
        .into_iter()
        .find(|(s, _)| *s == status)
        .map(|(_, category)| category);
        if let Some(category) = expected_category {
            for m in &found {
                assert_eq!(m.category, category, "wrong category for {m:?}");
            }
        }
    }

    /// Asserts that nothing with a status other than fmi2OK was logged.
    pub fn assert_no_problems(&self) {
        let problems: Vec<_> = self
            .all()
            .into_iter()
            .filter(|m| m.status != fmi2Status_fmi2OK)
            .collect();
        assert!(problems.is_empty(), "unexpected messages: {problems:#?}");
    }
}

/// Converts a possibly NULL C string to an owned string.
///
/// # Safety
/// `p` is NULL or NUL-terminated and valid for the call.
unsafe fn string(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".to_owned()
    } else {
        // SAFETY: forwarded contract.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// The logger callback, written without the variadic part.
///
/// SAFETY (of using it as fmi2CallbackLogger): stable Rust cannot define a C-variadic function,
/// so this non-variadic function with one extra `*const c_char` parameter is transmuted to the
/// variadic pointer type. On the SysV x86_64 ABI (and AAPCS64 on Linux), the leading named
/// arguments and the first variadic pointer argument are passed in the same integer registers as
/// for a non-variadic call with the same parameter list (the variadic caller additionally sets
/// %al, which a non-variadic callee ignores), so the call is sound on those targets (enforced by
/// the `compile_error!` above). The FMU always calls the logger with format "%s" and exactly one
/// string argument (fmi2/src/ffi.rs, `host_sink`); `arg` is read only when the format is "%s".
unsafe extern "C" fn collect_message(
    environment: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    // SAFETY: the FMU passes NUL-terminated strings valid during the call.
    let format = unsafe { string(format) };
    let text = if format == "%s" {
        // SAFETY: with "%s" the one variadic argument is a NUL-terminated string.
        unsafe { string(arg) }
    } else {
        format.clone()
    };
    let message = Message {
        // SAFETY: as above.
        instance: unsafe { string(instance_name) },
        status,
        // SAFETY: as above.
        category: unsafe { string(category) },
        format,
        text,
    };
    if environment.is_null() {
        eprintln!("log message without componentEnvironment: {message:?}");
        return;
    }
    // SAFETY: every environment we hand to fmi2Instantiate is a `&LogBook` that outlives the
    // instance (see `Instance`); it is shared, so a `&` is all that is created.
    let book = unsafe { &*environment.cast::<LogBook>() };
    // A poisoned lock (a failed assertion elsewhere) must not unwind out of an extern "C" fn.
    match book.messages.lock() {
        Ok(mut messages) => messages.push(message),
        Err(poisoned) => poisoned.into_inner().push(message),
    }
}

type PlainLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// The collecting logger as the FMI callback type.
pub fn logger_callback() -> fmi2CallbackLogger {
    let plain: PlainLogger = collect_message;
    // SAFETY: see `collect_message`: same leading parameters, called with exactly one variadic
    // pointer argument, on a target where that matches the non-variadic convention.
    Some(unsafe { std::mem::transmute::<PlainLogger, Fun<fmi2CallbackLogger>>(plain) })
}

/// Callback struct whose environment is `book`.
pub fn callbacks(book: &LogBook) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: logger_callback(),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::from_ref(book).cast_mut().cast(),
    }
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

/// The Model Exchange fmi2* functions of the loaded library (the ones [`Api`] lacks).
pub struct MeApi {
    pub enter_event_mode: Fun<fmi2EnterEventModeTYPE>,
    pub new_discrete_states: Fun<fmi2NewDiscreteStatesTYPE>,
    pub enter_continuous_time_mode: Fun<fmi2EnterContinuousTimeModeTYPE>,
    pub completed_integrator_step: Fun<fmi2CompletedIntegratorStepTYPE>,
    pub set_time: Fun<fmi2SetTimeTYPE>,
    pub set_continuous_states: Fun<fmi2SetContinuousStatesTYPE>,
    pub get_derivatives: Fun<fmi2GetDerivativesTYPE>,
    pub get_event_indicators: Fun<fmi2GetEventIndicatorsTYPE>,
    pub get_continuous_states: Fun<fmi2GetContinuousStatesTYPE>,
    pub get_nominals_of_continuous_states: Fun<fmi2GetNominalsOfContinuousStatesTYPE>,
}

/// The Model Exchange functions, resolved once per test process in the library [`api`] loaded.
pub fn me_api() -> &'static MeApi {
    static ME_API: OnceLock<MeApi> = OnceLock::new();
    ME_API.get_or_init(|| {
        let c_path = CString::new(api().path.to_str().unwrap()).unwrap();
        // SAFETY: a NUL-terminated path of the library `api()` already holds open, so this
        // returns the same handle (reference count + 1, never closed).
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        assert!(!handle.is_null(), "dlopen: {}", dl_error());
        MeApi {
            enter_event_mode: symbol::<fmi2EnterEventModeTYPE>(handle, "fmi2EnterEventMode"),
            new_discrete_states: symbol::<fmi2NewDiscreteStatesTYPE>(
                handle,
                "fmi2NewDiscreteStates",
            ),
            enter_continuous_time_mode: symbol::<fmi2EnterContinuousTimeModeTYPE>(
                handle,
                "fmi2EnterContinuousTimeMode",
            ),
            completed_integrator_step: symbol::<fmi2CompletedIntegratorStepTYPE>(
                handle,
                "fmi2CompletedIntegratorStep",
            ),
            set_time: symbol::<fmi2SetTimeTYPE>(handle, "fmi2SetTime"),
            set_continuous_states: symbol::<fmi2SetContinuousStatesTYPE>(
                handle,
                "fmi2SetContinuousStates",
            ),
            get_derivatives: symbol::<fmi2GetDerivativesTYPE>(handle, "fmi2GetDerivatives"),
            get_event_indicators: symbol::<fmi2GetEventIndicatorsTYPE>(
                handle,
                "fmi2GetEventIndicators",
            ),
            get_continuous_states: symbol::<fmi2GetContinuousStatesTYPE>(
                handle,
                "fmi2GetContinuousStates",
            ),
            get_nominals_of_continuous_states: symbol::<fmi2GetNominalsOfContinuousStatesTYPE>(
                handle,
                "fmi2GetNominalsOfContinuousStates",
            ),
        }
    })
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
