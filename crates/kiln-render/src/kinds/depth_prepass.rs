//! `depth_prepass`: opaque and masked meshes into depth, front to back order being left to
//! the depth test. Masked materials run a fragment shader that discards below the cutoff.
//! With a color attachment it also writes each pixel's view-space normal, octahedrally
//! encoded (`scene/prepass.wgsl`), for GTAO and other screen-space passes.

use super::scene_common::{DepthOnly, depth_only_sets, reversed_z};
use super::scene_draw::SceneDraw;
use crate::pass::{CreateContext, PassImpl};
use kiln_graph::plan::PlannedPass;

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("a depth prepass needs a scene")?;
    let device = &ctx.gpu.device;
    let module = ctx.gpu.modules.scene(device, "scene/prepass.wgsl")?;
    let targets = ctx.render_target(pass);
    let depth_format = targets
        .depth_format
        .ok_or("a depth prepass writes a depth attachment")?;
    let reversed = reversed_z(scene);
    let compare = if reversed {
        wgpu::CompareFunction::Greater
    } else {
        wgpu::CompareFunction::Less
    };
    // One color attachment at most: the view-space normals, octahedrally encoded.
    let normals = match targets.color_formats[..] {
        [] => None,
        [format] => Some(format),
        _ => return Err("a depth prepass writes at most one color target, its normals".into()),
    };
    let sets = depth_only_sets(
        device,
        scene,
        &module,
        &DepthOnly {
            label: &pass.name,
            depth_format,
            compare,
            cull_back: true,
            bias: Default::default(),
            unclipped: false,
            normals,
        },
    );
    Ok(Box::new(SceneDraw {
        sets,
        reversed_z: reversed,
        target: targets,
    }))
}
