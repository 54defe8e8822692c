//! `fullscreen`: a generic fragment pass over one triangle, defined by its WGSL and the graph
//! entry alone. Bindings follow docs/shader-bindings.md: group 0 holds the pass's resources
//! by position, group 1 its parameter block, group 2 the shared samplers it uses.

use super::generic_bindings::{GenericBindings, bindings};
use super::triangle::{ScreenTriangle, Stage, triangle_pipeline};
use crate::generic::shader_module;
use crate::pass::{CreateContext, PassImpl};
use kiln_graph::plan::PlannedPass;

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let device = &ctx.gpu.device;
    let (interface, shader) = ctx
        .shaders
        .interface(&pass.name)
        .ok_or("its shader did not check against the graph")?;
    let vertex = ctx
        .shaders
        .fullscreen_vertex
        .as_ref()
        .ok_or("the shared fullscreen vertex stage `common/fullscreen.wgsl` is missing")?;
    let fragment = shader_module(device, shader, &interface.shader);
    let vertex = shader_module(device, vertex, "fullscreen vertex");

    let GenericBindings { layouts, groups } =
        bindings(ctx, pass, interface, wgpu::ShaderStages::FRAGMENT)?;
    let layout_refs: Vec<Option<&wgpu::BindGroupLayout>> =
        layouts.iter().map(|l| l.as_ref()).collect();
    let targets = ctx.render_target(pass);
    let pipeline = triangle_pipeline(
        device,
        &pass.name,
        &layout_refs,
        Stage {
            module: &vertex,
            entry: "vs_main",
        },
        Stage {
            module: &fragment,
            entry: &interface.entry,
        },
        &targets.color_formats,
        None,
    );
    Ok(Box::new(ScreenTriangle {
        pipeline,
        groups,
        target: targets,
    }))
}
