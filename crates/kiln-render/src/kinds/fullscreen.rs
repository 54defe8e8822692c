//! `fullscreen`: a generic fragment pass over one triangle, defined by its WGSL and the graph
//! entry alone. Bindings follow docs/shader-bindings.md: group 0 holds the pass's resources
//! by position, group 1 its parameter block, group 2 the shared samplers it uses.

use super::generic_bindings::{GenericBindings, ParamsBlock, bindings, rewrite_params};
use super::triangle::{ScreenTriangle, Stage, triangle_pipeline};
use crate::commands::Commands;
use crate::pass::{CreateContext, PassImpl, RecordContext};
use kiln_graph::plan::PlannedPass;

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let device = &ctx.gpu.device;
    let (interface, shader) = ctx
        .shaders
        .of(pass)
        .ok_or("its shader did not check against the graph")?;
    let vertex = ctx
        .shaders
        .fullscreen_vertex
        .as_ref()
        .ok_or("the shared fullscreen vertex stage `common/fullscreen.wgsl` is missing")?;
    let fragment = ctx.gpu.modules.composed(device, shader, &interface.shader);
    let vertex = ctx
        .gpu
        .modules
        .composed(device, vertex, "fullscreen vertex");

    let GenericBindings {
        layouts,
        groups,
        params,
        ..
    } = bindings(ctx, pass, interface, wgpu::ShaderStages::FRAGMENT)?;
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
    Ok(Box::new(Fullscreen {
        triangle: ScreenTriangle {
            pipeline,
            groups,
            target: targets,
            uses_view: interface.uses_view,
        },
        params,
    }))
}

struct Fullscreen {
    triangle: ScreenTriangle,
    params: Option<ParamsBlock>,
}

impl PassImpl for Fullscreen {
    fn params_changed(&mut self, ctx: &CreateContext<'_>, pass: &PlannedPass) -> bool {
        rewrite_params(&self.params, ctx, pass)
    }

    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        self.triangle.record(pass, frame, out);
    }
}
