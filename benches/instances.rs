//! The memory of one instance (heap bytes from glibc's mallinfo2 across 10,000 live instances)
//! and the time to instantiate and free 10,000 instances through the C API. Prints one JSON
//! line; `scripts/bench.sh` runs it.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use common::*;

#[repr(C)]
struct MallInfo2 {
    arena: usize,
    ordblks: usize,
    smblks: usize,
    hblks: usize,
    hblkhd: usize,
    usmblks: usize,
    fsmblks: usize,
    uordblks: usize,
    fordblks: usize,
    keepcost: usize,
}

unsafe extern "C" {
    fn mallinfo2() -> MallInfo2;
}

fn heap_in_use() -> usize {
    // SAFETY: mallinfo2 only reads the allocator's statistics.
    let info = unsafe { mallinfo2() };
    info.uordblks + info.hblkhd
}

const N: usize = 10_000;

fn main() {
    let fmu = load();
    let callbacks = callbacks();
    let guid = guid();
    let instantiate = || {
        // SAFETY: valid strings; the callbacks outlive every instance.
        unsafe {
            fmu.fmi2Instantiate(
                c"valve".as_ptr(),
                fmi_sys::fmi2::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///tmp".as_ptr(),
                &callbacks,
                0,
                0,
            )
        }
    };
    let mut live = Vec::with_capacity(N);
    // Warm up: the allocator's arenas and the FMU's first-call work.
    // SAFETY: an instance from fmi2Instantiate, freed once.
    unsafe { fmu.fmi2FreeInstance(instantiate()) };
    let before = heap_in_use();
    for _ in 0..N {
        let c = instantiate();
        assert!(!c.is_null());
        // SAFETY: a live instance.
        unsafe {
            fmu.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
            fmu.fmi2EnterInitializationMode(c);
            fmu.fmi2ExitInitializationMode(c);
        }
        live.push(c);
    }
    let per_instance = (heap_in_use() - before) as f64 / N as f64;
    for c in live {
        // SAFETY: each instance is freed once.
        unsafe { fmu.fmi2FreeInstance(c) };
    }

    let start = Instant::now();
    for _ in 0..N {
        // SAFETY: an instance from fmi2Instantiate, freed once.
        unsafe { fmu.fmi2FreeInstance(instantiate()) };
    }
    let instantiate_free = start.elapsed().as_secs_f64();
    println!(
        "{{\"instances\": {N}, \"heap_bytes_per_instance\": {per_instance:.1}, \
         \"instantiate_and_free_seconds\": {instantiate_free:.6}, \
         \"per_instance_microseconds\": {:.3}}}",
        instantiate_free / N as f64 * 1e6
    );
}
