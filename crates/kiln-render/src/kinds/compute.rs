//! `compute`: a generic dispatch defined by its WGSL and the graph entry alone. Its size is
//! the graph's `dispatch:` (per texel of a named resource, per tile, or fixed), or else one
//! invocation per texel of the first texture the pass writes (one per element of the first
//! written buffer, counted in 4-byte words, when it writes no texture), at the shader's
//! workgroup size.

use super::generic_bindings::{
    GenericBindings, ParamsBlock, bind_view_group, bindings, rewrite_params,
};
use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, PassImpl, RecordContext};
use crate::resources::Bound;
use kiln_graph::plan::{PlannedDispatch, PlannedPass};

struct Compute {
    pipeline: wgpu::ComputePipeline,
    /// The shader reads the view group (`@group(3)`).
    uses_view: bool,
    groups: Vec<(u32, wgpu::BindGroup)>,
    params: Option<ParamsBlock>,
    workgroups: [u32; 3],
}

/// Workgroups to cover `extent` invocations with groups of `size`.
pub fn workgroups(extent: [u32; 3], size: [u32; 3]) -> [u32; 3] {
    [0, 1, 2].map(|i| extent[i].div_ceil(size[i].max(1)).max(1))
}

/// Invocations for a pass without `dispatch:`: the first texture it writes, or the words
/// of the first buffer.
fn written_extent(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<[u32; 3], String> {
    let written = pass
        .accesses
        .iter()
        .filter(|a| a.access.writes())
        .filter_map(|a| ctx.resource(&a.resource));
    let mut extent = None;
    let mut words = None;
    for b in written {
        match b {
            Bound::Texture { texture, .. } if extent.is_none() => {
                extent = Some([
                    texture.width(),
                    texture.height(),
                    texture.depth_or_array_layers(),
                ])
            }
            Bound::Buffer { size, .. } if words.is_none() => {
                words = Some([(size / 4) as u32, 1, 1])
            }
            _ => {}
        }
    }
    extent.or(words).ok_or_else(|| {
        "a compute pass must write a texture or a buffer to size its dispatch, or give `dispatch:`"
            .to_string()
    })
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let device = &ctx.gpu.device;
    let (interface, shader) = ctx
        .shaders
        .of(pass)
        .ok_or("its shader did not check against the graph")?;
    let size = interface
        .workgroup_size
        .ok_or("the entry point's workgroup size is not a constant")?;
    // The graph's `dispatch:`, or one invocation per texel of the first texture the
    // pass writes (per word of the first buffer).
    let (extent, groups_needed) = match pass.dispatch {
        Some(PlannedDispatch::Workgroups(w)) => (w, w),
        Some(PlannedDispatch::Invocations(e)) => (e, workgroups(e, size)),
        None => {
            let e = written_extent(ctx, pass)?;
            (e, workgroups(e, size))
        }
    };
    let limit = device.limits().max_compute_workgroups_per_dimension;
    if let Some(axis) = (0..3).find(|&i| groups_needed[i] > limit) {
        return Err(format!(
            "its dispatch needs {} workgroups along {}, past this device's limit of {limit}: \
             {} invocations at a workgroup size of {}; make the shader's workgroup larger or \
             the written resource smaller",
            groups_needed[axis],
            ["x", "y", "z"][axis],
            extent[axis],
            size[axis]
        ));
    }
    let GenericBindings {
        layouts,
        groups,
        params,
        layout_key,
    } = bindings(ctx, pass, interface, wgpu::ShaderStages::COMPUTE)?;
    let pipeline = ctx
        .gpu
        .modules
        .compute_pipeline(shader, &interface.entry, layout_key, || {
            let layout_refs: Vec<Option<&wgpu::BindGroupLayout>> =
                layouts.iter().map(|l| l.as_ref()).collect();
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(&pass.name),
                bind_group_layouts: &layout_refs,
                immediate_size: 0,
            });
            let module = ctx.gpu.modules.composed(device, shader, &interface.shader);
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(&pass.name),
                layout: Some(&layout),
                module: &module,
                entry_point: Some(&interface.entry),
                compilation_options: Default::default(),
                cache: None,
            })
        });
    Ok(Box::new(Compute {
        pipeline,
        uses_view: interface.uses_view,
        groups,
        params,
        workgroups: groups_needed,
    }))
}

impl PassImpl for Compute {
    fn params_changed(&mut self, ctx: &CreateContext<'_>, pass: &PlannedPass) -> bool {
        rewrite_params(&self.params, ctx, pass)
    }

    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        out.push(Command::BeginCompute {
            label: &pass.name,
            stamps: Default::default(),
        });
        out.push(Command::ComputePipeline(&self.pipeline));
        for (index, group) in &self.groups {
            out.push(Command::BindGroup(*index, group));
        }
        bind_view_group(self.uses_view, frame, out);
        out.push(Command::Dispatch(self.workgroups));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn workgroups_cover_every_texel() {
        assert_eq!(workgroups([320, 180, 1], [8, 8, 1]), [40, 23, 1]);
        assert_eq!(workgroups([1, 1, 1], [64, 1, 1]), [1, 1, 1]);
        assert_eq!(workgroups([160, 90, 64], [4, 4, 4]), [40, 23, 16]);
    }
}
