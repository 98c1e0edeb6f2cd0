//! Cost of one 1 ms communication step: through the packaged FMI 2.0 and FMI 3.0 FMUs' C ABIs
//! against the Rust solver called directly, measured side by side (interleaved rounds) in one
//! run, with the FMI 3.0 / FMI 2.0 ratio, and the real-time factor at the default substep.
//!
//! Run `cargo run --release -p fmu-build` first (it writes target/fmu/eye.fmu and
//! target/fmu/fmi3/eye.fmu), then `cargo bench --bench step_cost`.

use std::ffi::{CString, c_void};
use std::io::Read;
use std::path::{Path, PathBuf};

use eye::Plant;
use eye::model::Drives;
use fmi_sys::fmi2::*;
use fmi_sys::fmi3::{fmi3Boolean, fmi3Float64, fmi3Instance, fmi3Status, fmi3String};
use fmu_core::Model;

/// Communication step, s.
const STEP: f64 = 1e-3;
/// Steps per round: a 10 deg pulse-step saccade and its fixation, 0.5 s.
const STEPS_PER_ROUND: usize = 500;
/// Interleaved rounds per variant.
const ROUNDS: usize = 15;

fn cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec into the valid `t`.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    assert_eq!(rc, 0, "clock_gettime failed");
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// The seed's 10 deg pulse-step drives (docs/model.md §4.2) at step `i`, onset at 0.
fn drives(i: usize) -> [f64; 2] {
    let t = i as f64 * STEP;
    [
        if t < 0.020 { 165.0 } else { 44.1 },
        if t < 0.026 { 0.5 } else { 13.2 },
    ]
}

/// The plant's shared library, extracted from the packaged FMU `fmu` (relative to the
/// workspace) at `entry`, written to `target/<out>`.
fn extract_library(fmu: &str, entry: &str, out: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fmu = root.join(fmu);
    let file = std::fs::File::open(&fmu).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run `cargo run --release -p fmu-build` first",
            fmu.display()
        )
    });
    let mut archive = zip::ZipArchive::new(file).expect("eye.fmu is a zip archive");
    let mut entry = archive
        .by_name(entry)
        .unwrap_or_else(|e| panic!("{}: no {entry}: {e}", fmu.display()));
    let mut bytes = Vec::new();
    entry.read_to_end(&mut bytes).unwrap();
    let out = root.join("target").join(out);
    std::fs::write(&out, bytes).unwrap();
    out
}

struct Api {
    instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    enter_initialization: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit_initialization: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    reset: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    set_real: unsafe extern "C" fn(fmi2Component, *const u32, usize, *const fmi2Real) -> fmi2Status,
    get_real: unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut fmi2Real) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    free_instance: unsafe extern "C" fn(fmi2Component),
}

fn open(path: &Path) -> *mut c_void {
    let c_path = CString::new(path.to_str().unwrap()).unwrap();
    // SAFETY: dlopen with a valid NUL-terminated path; the handle is kept for the process.
    let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
    assert!(!handle.is_null(), "dlopen {} failed", path.display());
    handle
}

/// The function pointer of type `F` exported as `name`.
fn symbol<F>(handle: *mut c_void, name: &str) -> F {
    let c_name = CString::new(name).unwrap();
    // SAFETY: valid handle and NUL-terminated name.
    let p = unsafe { libc::dlsym(handle, c_name.as_ptr()) };
    assert!(!p.is_null(), "{name} not exported");
    assert_eq!(std::mem::size_of::<F>(), std::mem::size_of::<*mut c_void>());
    // SAFETY: `F` is a function-pointer type of the same size; the symbol is the FMI function of
    // that name, whose signature the FMU checks at compile time against the fmi-sys *TYPE
    // aliases, and the pointer types in `Api` and `Api3` are the same.
    unsafe { std::mem::transmute_copy::<*mut c_void, F>(&p) }
}

fn load(path: &Path) -> Api {
    let handle = open(path);
    Api {
        instantiate: symbol(handle, "fmi2Instantiate"),
        enter_initialization: symbol(handle, "fmi2EnterInitializationMode"),
        exit_initialization: symbol(handle, "fmi2ExitInitializationMode"),
        reset: symbol(handle, "fmi2Reset"),
        set_real: symbol(handle, "fmi2SetReal"),
        get_real: symbol(handle, "fmi2GetReal"),
        do_step: symbol(handle, "fmi2DoStep"),
        free_instance: symbol(handle, "fmi2FreeInstance"),
    }
}

/// The FMI 3.0 functions of one round.
struct Api3 {
    instantiate: unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *const u32,
        usize,
        *mut c_void,
        fmi_sys::fmi3::fmi3LogMessageCallback,
        fmi_sys::fmi3::fmi3IntermediateUpdateCallback,
    ) -> fmi3Instance,
    enter_initialization: unsafe extern "C" fn(
        fmi3Instance,
        fmi3Boolean,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        fmi3Float64,
    ) -> fmi3Status,
    exit_initialization: unsafe extern "C" fn(fmi3Instance) -> fmi3Status,
    reset: unsafe extern "C" fn(fmi3Instance) -> fmi3Status,
    set_float64:
        unsafe extern "C" fn(fmi3Instance, *const u32, usize, *const f64, usize) -> fmi3Status,
    get_float64:
        unsafe extern "C" fn(fmi3Instance, *const u32, usize, *mut f64, usize) -> fmi3Status,
    #[allow(clippy::type_complexity)]
    do_step: unsafe extern "C" fn(
        fmi3Instance,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ) -> fmi3Status,
    free_instance: unsafe extern "C" fn(fmi3Instance),
}

fn load3(path: &Path) -> Api3 {
    let handle = open(path);
    Api3 {
        instantiate: symbol(handle, "fmi3InstantiateCoSimulation"),
        enter_initialization: symbol(handle, "fmi3EnterInitializationMode"),
        exit_initialization: symbol(handle, "fmi3ExitInitializationMode"),
        reset: symbol(handle, "fmi3Reset"),
        set_float64: symbol(handle, "fmi3SetFloat64"),
        get_float64: symbol(handle, "fmi3GetFloat64"),
        do_step: symbol(handle, "fmi3DoStep"),
        free_instance: symbol(handle, "fmi3FreeInstance"),
    }
}

/// The round of [`round_fmi`] through the FMI 3.0 ABI.
fn round_fmi3(api: &Api3, c: fmi3Instance) -> (f64, f64) {
    let inputs = [10u32, 11];
    let theta = [1u32];
    let mut out = [0.0];
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    // SAFETY: c is a live instance of this library; arrays match their lengths.
    unsafe {
        assert_eq!((api.reset)(c), 0);
        assert_eq!(
            (api.enter_initialization)(c, false, 0.0, 0.0, false, 0.0),
            0
        );
        assert_eq!((api.exit_initialization)(c), 0);
    }
    let start = cpu_seconds();
    for i in 0..STEPS_PER_ROUND {
        let values = drives(i);
        // SAFETY: as above; the out-pointers are live locals.
        unsafe {
            (api.set_float64)(c, inputs.as_ptr(), 2, values.as_ptr(), 2);
            let status = (api.do_step)(
                c,
                i as f64 * STEP,
                STEP,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            );
            debug_assert_eq!(status, 0);
            (api.get_float64)(c, theta.as_ptr(), 1, out.as_mut_ptr(), 1);
        }
    }
    (cpu_seconds() - start, out[0])
}

fn round_fmi(api: &Api, c: fmi2Component) -> (f64, f64) {
    let inputs = [10u32, 11];
    let theta = [1u32];
    let mut out = [0.0];
    // SAFETY: c is a live instance of this library; arrays match their lengths.
    unsafe {
        assert_eq!((api.reset)(c), fmi2Status_fmi2OK);
        assert_eq!((api.enter_initialization)(c), fmi2Status_fmi2OK);
        assert_eq!((api.exit_initialization)(c), fmi2Status_fmi2OK);
    }
    let start = cpu_seconds();
    for i in 0..STEPS_PER_ROUND {
        let values = drives(i);
        // SAFETY: as above.
        unsafe {
            (api.set_real)(c, inputs.as_ptr(), 2, values.as_ptr());
            let status = (api.do_step)(c, i as f64 * STEP, STEP, fmi2True as fmi2Boolean);
            debug_assert_eq!(status, fmi2Status_fmi2OK);
            (api.get_real)(c, theta.as_ptr(), 1, out.as_mut_ptr());
        }
    }
    (cpu_seconds() - start, out[0])
}

/// The same work calling the Rust solver directly.
fn round_direct() -> (f64, f64) {
    let mut plant = Plant::new();
    let start = cpu_seconds();
    for i in 0..STEPS_PER_ROUND {
        let [n1, n2] = drives(i);
        plant.drives = Drives {
            muscle1: n1,
            muscle2: n2,
        };
        plant.advance(i as f64 * STEP, STEP).unwrap();
        std::hint::black_box(plant.state.theta);
    }
    (cpu_seconds() - start, plant.state.theta)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return; // `cargo test --benches` asks for the list of benchmarks.
    }
    let api = load(&extract_library(
        "target/fmu/eye.fmu",
        "binaries/linux64/eye.so",
        "bench-eye.so",
    ));
    let api3 = load3(&extract_library(
        "target/fmu/fmi3/eye.fmu",
        "binaries/x86_64-linux/eye.so",
        "bench-eye-fmi3.so",
    ));
    let name = CString::new("bench").unwrap();
    let guid = CString::new(eye::variables::GUID).unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    // SAFETY: valid strings and callback struct for the duration of the call.
    let c = unsafe {
        (api.instantiate)(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null(), "fmi2Instantiate failed");
    // SAFETY: valid strings for the duration of the call; no callbacks.
    let c3 = unsafe {
        (api3.instantiate)(
            name.as_ptr(),
            guid.as_ptr(),
            std::ptr::null(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            None,
        )
    };
    assert!(!c3.is_null(), "fmi3InstantiateCoSimulation failed");

    // Warm-up, and the check that both paths compute the same thing.
    let (_, theta_fmi) = round_fmi(&api, c);
    let (_, theta_fmi3) = round_fmi3(&api3, c3);
    let (_, theta_direct) = round_direct();
    assert_eq!(theta_fmi, theta_direct, "FMU and direct solver disagree");
    assert_eq!(theta_fmi3, theta_fmi, "FMI 3.0 and FMI 2.0 disagree");

    let mut fmi = Vec::new();
    let mut fmi3 = Vec::new();
    let mut direct = Vec::new();
    let mut ratios = Vec::new();
    let mut ratios3 = Vec::new();
    for _ in 0..ROUNDS {
        let (a, _) = round_fmi(&api, c);
        let (a3, _) = round_fmi3(&api3, c3);
        let (b, _) = round_direct();
        fmi.push(a);
        fmi3.push(a3);
        direct.push(b);
        ratios.push(a / b);
        ratios3.push(a3 / a);
    }
    // SAFETY: c and c3 are live and not used afterwards.
    unsafe {
        (api.free_instance)(c);
        (api3.free_instance)(c3);
    }

    let per_step = |v: Vec<f64>| median(v) / STEPS_PER_ROUND as f64;
    let fmi_step = per_step(fmi);
    let fmi3_step = per_step(fmi3);
    let direct_step = per_step(direct);
    let substeps = eye::solver::substep_count(STEP, eye::SolverSettings::DEFAULT.rk4_substep);
    println!("eye plant, 1 ms communication steps, {substeps} RK4 substeps of 10 us each");
    println!(
        "  via the packaged FMU's C ABI (SetReal+DoStep+GetReal): {:9.2} us/step",
        fmi_step * 1e6
    );
    println!(
        "  via the FMI 3.0 FMU's C ABI (SetFloat64+DoStep+GetFloat64): {:9.2} us/step",
        fmi3_step * 1e6
    );
    println!(
        "  Rust solver called directly:                           {:9.2} us/step",
        direct_step * 1e6
    );
    println!(
        "  FMI layer overhead ratio (median of {ROUNDS} interleaved rounds): {:.4}",
        median(ratios)
    );
    println!(
        "  FMI 3.0 / FMI 2.0 DoStep cost (median of {ROUNDS} interleaved rounds): {:.4} (target <= 1.02)",
        median(ratios3)
    );
    println!(
        "  real-time factor at the default substep: {:.1} simulated s per CPU s",
        STEP / fmi_step
    );
}
