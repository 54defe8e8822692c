//! Built-in pass kinds.

pub mod blit;
pub mod compute;
pub mod copy;
pub mod deferred_lighting;
pub mod depth_prepass;
pub mod forward_pbr;
pub mod fullscreen;
pub mod gbuffer;
mod generic_bindings;
pub mod param;
mod scene_common;
mod scene_draw;
mod shading_inputs;
pub mod shadow_cascades;
pub mod skinning;
pub mod sky;
mod sky_luts;
mod triangle;

use crate::registry::{Contract, Registry};

/// The registry with every kind this crate implements, and what each supports.
pub fn builtin() -> Registry {
    let mut r = Registry::default();
    let plain = |max_colors| Contract {
        max_colors,
        slots: &[],
    };
    r.register("copy", copy::create, plain(0));
    r.register("blit", blit::create, plain(1));
    // Depth, and the optional normals target.
    r.register("depth_prepass", depth_prepass::create, plain(1));
    r.register(
        "forward_pbr",
        forward_pbr::create,
        Contract {
            max_colors: 1,
            slots: &["ao", "shadows", "light_grid"],
        },
    );
    // Albedo, normals, material and the HDR target for emission.
    r.register("gbuffer", gbuffer::create, plain(gbuffer::COLOR_TARGETS));
    r.register(
        "deferred_lighting",
        deferred_lighting::create,
        Contract {
            max_colors: 1,
            slots: &[
                "albedo",
                "normal",
                "material",
                "depth",
                "ao",
                "shadows",
                "light_grid",
            ],
        },
    );
    r.register("fullscreen", fullscreen::create, plain(8));
    r.register("compute", compute::create, plain(0));
    r.register("shadow_cascades", shadow_cascades::create, plain(0));
    r.register("sky", sky::create, plain(1));
    r.register("skinning", skinning::create, plain(0));
    r
}
