//! Built-in pass kinds.

pub mod blit;
pub mod copy;

use crate::registry::Registry;

/// The registry with every kind this crate implements.
pub fn builtin() -> Registry {
    let mut r = Registry::default();
    r.register("copy", copy::create);
    r.register("blit", blit::create);
    r
}
