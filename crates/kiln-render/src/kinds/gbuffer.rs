//! `gbuffer`: the scene's opaque and masked meshes into the G-buffer that
//! `deferred_lighting` shades (`scene/gbuffer.wgsl`). The material is read with the forward
//! pass's code (`scene/surface.wgsl`): masked materials are cut at their cutoff, double-sided
//! ones drawn unculled and seen from behind with their back's normal, normal maps bend the
//! stored normal, and the metallic-roughness, occlusion and emissive textures are applied.
//!
//! Four color attachments, each known by its format (a plan orders attachments by resource,
//! not as the pass lists them): albedo in `Rgba8UnormSrgb` (base color; alpha 0 for unlit
//! surfaces, else the dielectric's F90), normals in `Rg16Float` (the shading normal in view
//! space, octahedrally encoded as the prepass writes it), material in `Rgba8Unorm`
//! (metallic, perceptual roughness, the square root of the dielectric's F0, occlusion) and
//! the HDR target in `Rgba16Float`, which receives the emission; deferred lighting adds its
//! light onto it.
//! With a written depth attachment the nearest surface wins; after a prepass (read-only
//! depth) the pass tests for equality, as forward shading does.

use super::scene_common::{DrawSet, PipelineSpec, SetPipelines, pipeline, reversed_z};
use super::scene_draw::SceneDraw;
use crate::attachments::RenderTarget;
use crate::pass::{CreateContext, PassImpl};
use kiln_graph::plan::PlannedPass;

/// The format of each color output of `scene/gbuffer.wgsl`, by location: albedo, normals,
/// material and emission.
const OUTPUT_FORMATS: [(wgpu::TextureFormat, &str); 4] = [
    (wgpu::TextureFormat::Rgba8UnormSrgb, "albedo"),
    (wgpu::TextureFormat::Rg16Float, "normals"),
    (wgpu::TextureFormat::Rgba8Unorm, "material"),
    (wgpu::TextureFormat::Rgba16Float, "HDR target for emission"),
];

/// Albedo, normals, material and emission.
pub const COLOR_TARGETS: usize = OUTPUT_FORMATS.len();

/// The attachments reordered as the shader's outputs, each found by its format.
fn in_output_order(mut targets: RenderTarget) -> Result<RenderTarget, String> {
    let described = || {
        OUTPUT_FORMATS
            .iter()
            .map(|(f, what)| format!("{what} ({f:?})"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if targets.color_formats.len() != COLOR_TARGETS {
        return Err(format!(
            "a G-buffer pass writes {COLOR_TARGETS} color attachments, {}; this one writes {}",
            described(),
            targets.color_formats.len()
        ));
    }
    let mut colors: Vec<Option<_>> = targets.colors.drain(..).map(Some).collect();
    let mut ordered = Vec::with_capacity(COLOR_TARGETS);
    for (format, what) in OUTPUT_FORMATS {
        let mut at = targets
            .color_formats
            .iter()
            .enumerate()
            .filter(|(_, f)| **f == format);
        match (at.next(), at.next()) {
            (Some((i, _)), None) => ordered.push(colors[i].take().expect("each format once")),
            _ => {
                return Err(format!(
                    "a G-buffer pass needs exactly one {what} attachment in {format:?}; it writes                      {:?} (expected {})",
                    targets.color_formats,
                    described()
                ));
            }
        }
    }
    targets.colors = ordered;
    targets.color_formats = OUTPUT_FORMATS.iter().map(|(f, _)| *f).collect();
    Ok(targets)
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("a G-buffer pass needs a scene")?;
    let device = &ctx.gpu.device;
    let module = ctx.gpu.modules.scene(device, "scene/gbuffer.wgsl")?;
    let targets = in_output_order(ctx.render_target(pass))?;
    let depth_format = targets
        .depth_format
        .ok_or("a G-buffer pass needs a depth attachment")?;
    let reversed = reversed_z(scene);
    let (depth_write, depth_compare) = match (targets.depth_read_only, reversed) {
        (true, _) => (false, wgpu::CompareFunction::Equal),
        (false, true) => (true, wgpu::CompareFunction::Greater),
        (false, false) => (true, wgpu::CompareFunction::Less),
    };
    let layouts = [Some(&scene.frame_layout), Some(&scene.material_layout)];
    let make = |cull: Option<wgpu::Face>| {
        pipeline(
            device,
            &PipelineSpec {
                label: &pass.name,
                module: &module,
                fragment_entry: Some("fs_main"),
                layouts: &layouts,
                color_formats: &targets.color_formats,
                blend: None,
                depth_format: Some(depth_format),
                depth_write,
                depth_compare,
                cull,
                depth_bias: Default::default(),
                unclipped_depth: false,
            },
        )
    };
    let sets = [DrawSet::Opaque, DrawSet::Masked]
        .into_iter()
        .map(|set| SetPipelines {
            set,
            culled: make(Some(wgpu::Face::Back)),
            double_sided: make(None),
        })
        .collect();
    Ok(Box::new(SceneDraw {
        sets,
        reversed_z: reversed,
        target: targets,
    }))
}
