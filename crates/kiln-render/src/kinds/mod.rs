//! Built-in pass kinds.

pub mod blit;
pub mod compute;
pub mod copy;
pub mod depth_prepass;
pub mod forward_pbr;
pub mod fullscreen;
mod generic_bindings;
mod scene_common;
pub mod shadow_cascades;
pub mod sky;
mod triangle;

use crate::registry::Registry;
pub use scene_common::projection_reversed_z as scene_reversed_z;

/// The registry with every kind this crate implements.
pub fn builtin() -> Registry {
    let mut r = Registry::default();
    r.register("copy", copy::create);
    r.register("blit", blit::create);
    r.register("depth_prepass", depth_prepass::create);
    r.register("forward_pbr", forward_pbr::create);
    r.register("fullscreen", fullscreen::create);
    r.register("compute", compute::create);
    r.register("shadow_cascades", shadow_cascades::create);
    r.register("sky", sky::create);
    r
}
