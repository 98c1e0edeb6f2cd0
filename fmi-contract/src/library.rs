//! `dlopen` of an FMU's shared library and every fmi2* symbol, typed by fmi-sys's `fmi2*TYPE`
//! aliases (the standard's header).

use std::ffi::{CStr, CString, c_void};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use fmi_sys::fmi2::*;

#[cfg(not(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
)))]
compile_error!(
    "the contract suite assumes Linux on x86_64 or aarch64 (dlopen + variadic logger shim)"
);

/// The inner function type of an `fmi2*TYPE` alias (`Option<unsafe extern "C" fn ..>`).
pub trait Unwrapped {
    /// The function pointer type.
    type Function: Copy;
}
impl<F: Copy> Unwrapped for Option<F> {
    type Function = F;
}
/// The function pointer type of an `fmi2*TYPE` alias.
pub type Fun<T> = <T as Unwrapped>::Function;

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

fn symbol<T: Unwrapped>(handle: *mut c_void, name: &str) -> Fun<T> {
    assert_eq!(size_of::<Fun<T>>(), size_of::<*mut c_void>());
    let c_name = CString::new(name).unwrap();
    // SAFETY: handle is a live dlopen handle, c_name is NUL-terminated.
    let p = unsafe { libc::dlsym(handle, c_name.as_ptr()) };
    assert!(!p.is_null(), "symbol {name} missing: {}", dl_error());
    // SAFETY: the symbol is the FMU's implementation of the standard function `name`, whose C
    // signature is the one `T` was generated from; function and data pointers have the same
    // size and representation on the supported targets (asserted above).
    unsafe { std::mem::transmute_copy::<*mut c_void, Fun<T>>(&p) }
}

macro_rules! library {
    ($($field:ident: $ty:ident = $name:literal;)*) => {
        /// Every fmi2* function of one loaded library.
        pub struct Library {
            /// Where it was loaded from.
            pub path: PathBuf,
            $(#[doc = $name] pub $field: Fun<$ty>,)*
        }

        impl Library {
            fn load(path: &Path) -> Library {
                let c_path = CString::new(path.to_str().unwrap()).unwrap();
                // SAFETY: a NUL-terminated path; the library is never unloaded, so the
                // function pointers stay valid.
                let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
                assert!(!handle.is_null(), "dlopen({}) failed: {}", path.display(), dl_error());
                Library { path: path.to_owned(), $($field: symbol::<$ty>(handle, $name),)* }
            }
        }
    };
}

library! {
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
    enter_event_mode: fmi2EnterEventModeTYPE = "fmi2EnterEventMode";
    new_discrete_states: fmi2NewDiscreteStatesTYPE = "fmi2NewDiscreteStates";
    enter_continuous_time_mode: fmi2EnterContinuousTimeModeTYPE = "fmi2EnterContinuousTimeMode";
    completed_integrator_step: fmi2CompletedIntegratorStepTYPE = "fmi2CompletedIntegratorStep";
    set_time: fmi2SetTimeTYPE = "fmi2SetTime";
    set_continuous_states: fmi2SetContinuousStatesTYPE = "fmi2SetContinuousStates";
    get_derivatives: fmi2GetDerivativesTYPE = "fmi2GetDerivatives";
    get_event_indicators: fmi2GetEventIndicatorsTYPE = "fmi2GetEventIndicators";
    get_continuous_states: fmi2GetContinuousStatesTYPE = "fmi2GetContinuousStates";
    get_nominals_of_continuous_states: fmi2GetNominalsOfContinuousStatesTYPE = "fmi2GetNominalsOfContinuousStates";
}

impl Library {
    /// The library at `path`, loaded once per process.
    pub fn open(path: &Path) -> &'static Library {
        static LOADED: Mutex<Vec<&'static Library>> = Mutex::new(Vec::new());
        let mut loaded = LOADED.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(lib) = loaded.iter().find(|l| l.path == path) {
            return lib;
        }
        let lib: &'static Library = Box::leak(Box::new(Library::load(path)));
        loaded.push(lib);
        lib
    }
}

/// Path of `lib<stem>.so` built for this test run: `cargo test` builds every workspace FMU's
/// cdylib into `target/<profile>/deps`, next to the test executable (`target/<profile>/` is
/// refreshed only by `cargo build` and used only as a fallback).
pub fn library_path(stem: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("current_exe");
    let deps = exe.parent().expect("test executable has a directory");
    let file = format!("lib{stem}.so");
    let fresh = deps.join(&file);
    if fresh.is_file() {
        return fresh;
    }
    match deps.parent().map(|p| p.join(&file)).filter(|p| p.is_file()) {
        Some(path) => path,
        None => panic!(
            "{file} not found in {} nor its parent: build it (`cargo test --workspace` builds \
             every FMU of the workspace; alone: `cargo build -p <its crate>`)",
            deps.display()
        ),
    }
}
