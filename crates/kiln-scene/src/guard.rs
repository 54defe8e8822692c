//! Calls into dependencies that may panic on malformed input (`gltf`'s readers index and
//! unwrap in places, image decoders assert). Such a panic becomes an error about the file
//! instead of a crash.

use std::any::Any;
use std::cell::Cell;
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    /// How many guarded calls are running on this thread.
    static GUARD_DEPTH: Cell<u32> = const { Cell::new(0) };
}

/// Runs `f`, turning a panic into `Err(message)`.
pub fn catch_panic<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    GUARD_DEPTH.with(|d| d.set(d.get() + 1));
    // The closures passed here only read their inputs and build fresh values, so nothing is
    // left half-updated when they unwind.
    let result = panic::catch_unwind(AssertUnwindSafe(f));
    GUARD_DEPTH.with(|d| d.set(d.get() - 1));
    result.map_err(|payload| panic_message(payload.as_ref()))
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a non-text payload".to_string()
    }
}

/// Keeps the default panic message off stderr for panics that [`catch_panic`] catches (they
/// are reported as errors instead); every other panic is printed as before. For binaries;
/// calling it more than once is harmless.
pub fn silence_caught_panics() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if GUARD_DEPTH.with(|d| d.get()) == 0 {
                previous(info);
            }
        }));
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panics_become_messages() {
        silence_caught_panics();
        let r: Result<(), String> = catch_panic(|| panic!("bad index {}", 7));
        assert_eq!(r.unwrap_err(), "bad index 7");
        let r: Result<u8, String> = catch_panic(|| {
            let v: Vec<u8> = Vec::new();
            v[std::hint::black_box(3)]
        });
        assert!(r.unwrap_err().contains("index out of bounds"));
        assert_eq!(catch_panic(|| 5), Ok(5));
        GUARD_DEPTH.with(|d| assert_eq!(d.get(), 0));
    }
}
