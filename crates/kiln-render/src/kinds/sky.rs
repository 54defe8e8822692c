//! `sky`: the scene's atmosphere lit by its sun, through lookup tables (`sky_luts`), or the
//! scene's HDR environment, drawn behind everything already in the color target.

use super::param;
use super::scene_common::{check_depth_direction, reversed_z, scene_and_view};
use super::sky_luts::{LutSettings, SkyLuts, SkyViewKey, atmosphere_bytes};
use super::triangle::{Stage, triangle_pipeline};
use crate::attachments::RenderTarget;
use crate::bind_groups::{
    FILTERING_SAMPLER, FLOAT_TEXTURE_2D, UNIFORM_BUFFER, group_for, layout_for,
};
use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, FrameContext, PassImpl, RecordContext};
use crate::scene_gpu::GpuScene;
use crate::scene_gpu::bytes::Bytes;
use kiln_graph::plan::PlannedPass;
use kiln_scene::atmosphere::Atmosphere;

/// `SkyParams` in sky.wgsl: the atmosphere (five vec4s) and two vec4s.
const SKY_UNIFORM_BYTES: u64 = 7 * 16;

struct Sky {
    pipeline: wgpu::RenderPipeline,
    reversed_z: bool,
    uniform: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    /// Group 1, for the scene environment it was made from (`GpuScene::environment_id`).
    group: Option<(u64, wgpu::BindGroup)>,
    /// The bytes last written to `uniform`.
    uniform_written: Vec<u8>,
    luts: SkyLuts,
    target: RenderTarget,
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("the sky needs a scene")?;
    let device = &ctx.gpu.device;
    let module = ctx.gpu.modules.scene(device, "scene/sky.wgsl")?;
    let lut_module = ctx.gpu.modules.scene(device, "scene/sky_luts.wgsl")?;
    let targets = ctx.render_target(pass);
    let layout = layout_for(
        device,
        "sky",
        wgpu::ShaderStages::VERTEX_FRAGMENT,
        [
            UNIFORM_BUFFER,
            FLOAT_TEXTURE_2D,
            FILTERING_SAMPLER,
            FLOAT_TEXTURE_2D,
            FLOAT_TEXTURE_2D,
            FILTERING_SAMPLER,
        ],
    );
    // Only where nothing was drawn: the depth buffer still holds the far plane.
    let depth = targets.depth_format.map(|format| wgpu::DepthStencilState {
        format,
        depth_write_enabled: Some(false),
        depth_compare: Some(wgpu::CompareFunction::Equal),
        stencil: Default::default(),
        bias: Default::default(),
    });
    let pipeline = triangle_pipeline(
        device,
        &pass.name,
        &[Some(&scene.frame_layout), Some(&layout)],
        Stage {
            module: &module,
            entry: "vs_main",
        },
        Stage {
            module: &module,
            entry: "fs_main",
        },
        &targets.color_formats,
        depth,
    );
    Ok(Box::new(Sky {
        pipeline,
        reversed_z: reversed_z(scene),
        uniform: device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sky"),
            size: SKY_UNIFORM_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        }),
        layout,
        group: None,
        uniform_written: Vec::new(),
        luts: SkyLuts::new(device, &lut_module, LutSettings::of_pass(pass)),
        target: targets,
    }))
}

impl Sky {
    fn uniform_bytes(&self, pass: &PlannedPass, scene: &GpuScene, key: &SkyViewKey) -> Bytes {
        let (intensity, rotation, use_map) = match &scene.environment {
            Some(e) => (e.intensity, e.rotation, 1.0),
            None => (0.0, 0.0, 0.0),
        };
        let mut b = Bytes::default();
        // The atmosphere is the scene's (`Sky(..)` in the scene file). The graph chooses
        // only how the sun's disk is drawn and the tables' quality.
        atmosphere_bytes(&mut b, &key.atmosphere);
        b.f32s(&[
            param::number(pass, "sun_disk_scale"),
            use_map,
            intensity,
            rotation,
        ]);
        b.f32s(&[
            if self.reversed_z { 0.0 } else { 1.0 },
            scene.sky.intensity,
            key.camera_altitude,
            0.0,
        ]);
        debug_assert_eq!(b.0.len() as u64, SKY_UNIFORM_BYTES);
        b
    }
}

impl PassImpl for Sky {
    /// Follow the scene's atmosphere and sun and the camera's altitude: the tables are
    /// asked for the current key, and the uniform is written when its bytes change. The
    /// group changes only with the scene's environment.
    fn update(&mut self, pass: &PlannedPass, frame: &mut FrameContext<'_>) -> Result<(), String> {
        let scene = frame.scene()?;
        check_depth_direction(self.reversed_z, frame.view)?;
        let atmosphere = Atmosphere::of_sky(&scene.sky);
        let to_sun_y = scene.sun.as_ref().map_or(1.0, |s| s.to_sun.normalize().y);
        let key = SkyViewKey::new(atmosphere, to_sun_y, frame.view.position.y);
        // Without a sun or with a map, the sky draws no atmosphere: no table is needed.
        if scene.sun.is_some() && scene.environment.is_none() {
            self.luts.update(&frame.gpu.device, &frame.gpu.queue, key);
        }
        let bytes = self.uniform_bytes(pass, scene, &key).0;
        if bytes != self.uniform_written {
            frame.gpu.queue.write_buffer(&self.uniform, 0, &bytes);
            self.uniform_written = bytes;
        }
        if self.group.as_ref().map(|(id, _)| *id) == Some(scene.environment_id) {
            return Ok(());
        }
        let env_view = match &scene.environment {
            Some(e) => &e.view,
            None => &scene.black,
        };
        let group = group_for(
            &frame.gpu.device,
            "sky",
            &self.layout,
            [
                self.uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(env_view),
                wgpu::BindingResource::Sampler(&scene.environment_sampler),
                wgpu::BindingResource::TextureView(self.luts.sky_view()),
                wgpu::BindingResource::TextureView(self.luts.transmittance()),
                wgpu::BindingResource::Sampler(&self.luts.sampler),
            ],
        );
        self.group = Some((scene.environment_id, group));
        Ok(())
    }

    /// `sun_disk_scale` is in the uniform, which `update` writes again when it changes;
    /// the tables' sizes, sample counts and terms shape what was created.
    fn params_changed(&mut self, _: &CreateContext<'_>, pass: &PlannedPass) -> bool {
        LutSettings::of_pass(pass) == self.luts.settings
    }

    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        let (Some((_, view_group)), Some((_, group))) = (scene_and_view(frame), &self.group) else {
            return;
        };
        out.begin_render(&pass.name, &self.target);
        out.push(Command::RenderPipeline(&self.pipeline));
        out.push(Command::BindGroup(0, view_group));
        out.push(Command::BindGroup(1, group));
        out.push(Command::Draw {
            vertices: 0..3,
            instances: 0..1,
        });
    }
}
