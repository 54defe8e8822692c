//! The sky pass's three lookup tables (Hillaire 2020; `shaders/scene/sky_luts.wgsl`) and
//! when each is made again:
//! - transmittance and multiple scattering depend on the atmosphere alone: they are built
//!   on the first frame and again only when the scene's `Atmosphere` changes;
//! - the sky view depends on the atmosphere, the cosine of the sun's zenith angle and the
//!   camera's altitude (`SkyViewKey`): it is built again when any of the three changes.
//!   Its azimuth is measured from the sun's, so a sun turning about the vertical keeps it.
//!
//! They are built in the pass's `update`, before the frame is recorded
//! (`SkyLuts::update`).
//!
//! The tables are the pass's own textures, not graph resources: they outlive frames and
//! plans' transients, and nothing else reads them.

use super::param;
use crate::scene_gpu::bytes::Bytes;
use kiln_graph::plan::PlannedPass;
use kiln_scene::atmosphere::Atmosphere;

/// `LutParams` in sky_luts.wgsl: the atmosphere (five vec4s) and three vec4s.
const LUT_UNIFORM_BYTES: u64 = 8 * 16;

/// The quality parameters of the tables, read from the pass (`kiln_graph::kinds`, `sky`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LutSettings {
    pub transmittance_size: (u32, u32),
    pub transmittance_steps: u32,
    pub multiple_scattering_size: u32,
    /// Directions per axis: the sphere is sampled with its square.
    pub multiple_scattering_directions: u32,
    pub multiple_scattering_steps: u32,
    pub sky_view_size: (u32, u32),
    pub sky_view_steps: u32,
    /// Weights of single scattering, multiple scattering and the sunlit ground.
    pub terms: [f32; 3],
}

fn count(pass: &PlannedPass, name: &str) -> u32 {
    (param::number(pass, name).round() as u32).max(1)
}

impl LutSettings {
    pub fn of_pass(pass: &PlannedPass) -> LutSettings {
        let terms = match param::choice(pass, "scattering") {
            "single" => [1.0, 0.0, 0.0],
            "multiple" => [0.0, 1.0, 0.0],
            "ground" => [0.0, 0.0, 1.0],
            _ => [1.0, 1.0, 1.0],
        };
        LutSettings {
            transmittance_size: (
                count(pass, "transmittance_width"),
                count(pass, "transmittance_height"),
            ),
            transmittance_steps: count(pass, "transmittance_steps"),
            multiple_scattering_size: count(pass, "multiple_scattering_size"),
            multiple_scattering_directions: count(pass, "multiple_scattering_directions"),
            multiple_scattering_steps: count(pass, "multiple_scattering_steps"),
            sky_view_size: (
                count(pass, "sky_view_width"),
                count(pass, "sky_view_height"),
            ),
            sky_view_steps: count(pass, "sky_view_steps"),
            terms,
        }
    }
}

/// What the sky-view table was made for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyViewKey {
    pub atmosphere: Atmosphere,
    /// The y of the unit vector towards the sun.
    pub cos_sun_zenith: f32,
    /// Metres above the ground (world y = 0), clamped into the atmosphere.
    pub camera_altitude: f32,
}

impl SkyViewKey {
    /// The key for a camera at world height `camera_y`.
    pub fn new(atmosphere: Atmosphere, to_sun_y: f32, camera_y: f32) -> SkyViewKey {
        SkyViewKey {
            atmosphere,
            cos_sun_zenith: to_sun_y.clamp(-1.0, 1.0),
            camera_altitude: camera_y.clamp(0.0, atmosphere.thickness() - 1.0),
        }
    }
}

/// The five vec4s of `Atmosphere` in atmosphere.wgsl.
pub fn atmosphere_bytes(b: &mut Bytes, a: &Atmosphere) {
    b.f32s(&[
        a.bottom_radius,
        a.top_radius,
        a.rayleigh_scale_height,
        a.mie_scale_height,
    ]);
    let r = a.rayleigh_scattering;
    b.f32s(&[r.x, r.y, r.z, a.mie_scattering]);
    b.f32s(&[
        a.mie_extinction,
        a.mie_g,
        a.ozone_center,
        a.ozone_half_width,
    ]);
    let o = a.ozone_absorption;
    b.f32s(&[o.x, o.y, o.z, 0.0]);
    let g = a.ground_albedo;
    b.f32s(&[g.x, g.y, g.z, 0.0]);
}

struct Table {
    view: wgpu::TextureView,
    size: (u32, u32),
}

fn table(device: &wgpu::Device, label: &str, (width, height): (u32, u32)) -> Table {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::STORAGE_BINDING,
        view_formats: &[],
    });
    Table {
        view: texture.create_view(&Default::default()),
        size: (width, height),
    }
}

struct Build {
    pipeline: wgpu::ComputePipeline,
    group: wgpu::BindGroup,
    groups: [u32; 2],
}

pub struct SkyLuts {
    pub settings: LutSettings,
    transmittance: Table,
    /// The multiple-scattering table lives in the bind groups that read and write it.
    sky_view: Table,
    /// The tables are linear and clamped: the sky view's azimuth runs from 0 to π, not round.
    pub sampler: wgpu::Sampler,
    uniform: wgpu::Buffer,
    builds: [Build; 3],
    /// What the tables were built for.
    atmosphere_built: Option<Atmosphere>,
    sky_view_built: Option<SkyViewKey>,
}

impl SkyLuts {
    pub fn new(
        device: &wgpu::Device,
        module: &wgpu::ShaderModule,
        settings: LutSettings,
    ) -> SkyLuts {
        let transmittance = table(device, "sky transmittance", settings.transmittance_size);
        let multiple_scattering = table(
            device,
            "sky multiple scattering",
            (
                settings.multiple_scattering_size,
                settings.multiple_scattering_size,
            ),
        );
        let sky_view = table(device, "sky view", settings.sky_view_size);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("sky tables"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sky tables"),
            size: LUT_UNIFORM_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // Each entry's layout holds only the bindings it uses (binding i of the shader).
        let build = |entry: &str, target: &Table, reads: &[u32]| {
            let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: None,
                module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            });
            let mut entries = vec![wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }];
            for &binding in reads {
                let resource = match binding {
                    1 => wgpu::BindingResource::TextureView(&transmittance.view),
                    2 => wgpu::BindingResource::TextureView(&multiple_scattering.view),
                    _ => wgpu::BindingResource::Sampler(&sampler),
                };
                entries.push(wgpu::BindGroupEntry { binding, resource });
            }
            entries.push(wgpu::BindGroupEntry {
                binding: 4,
                resource: wgpu::BindingResource::TextureView(&target.view),
            });
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(entry),
                layout: &pipeline.get_bind_group_layout(0),
                entries: &entries,
            });
            Build {
                pipeline,
                group,
                groups: [target.size.0.div_ceil(8), target.size.1.div_ceil(8)],
            }
        };
        let builds = [
            build("transmittance", &transmittance, &[]),
            build("multiple_scattering", &multiple_scattering, &[1, 3]),
            build("sky_view", &sky_view, &[1, 2, 3]),
        ];
        SkyLuts {
            settings,
            transmittance,
            sky_view,
            sampler,
            uniform,
            builds,
            atmosphere_built: None,
            sky_view_built: None,
        }
    }

    pub fn sky_view(&self) -> &wgpu::TextureView {
        &self.sky_view.view
    }

    pub fn transmittance(&self) -> &wgpu::TextureView {
        &self.transmittance.view
    }

    /// Bring the tables up to `key`: what is out of date is built at once, in a
    /// submission of its own that the queue runs before the frame's, one compute pass per
    /// table in dependency order so each samples what the one before wrote. Building here
    /// rather than in the frame's command list means a frame that is prepared and dropped
    /// (a capture added, then the frame prepared again) cannot leave them stale; their GPU
    /// time is outside the sky pass's timestamps.
    pub fn update(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, key: SkyViewKey) {
        let atmosphere_stale = self.atmosphere_built != Some(key.atmosphere);
        if !atmosphere_stale && self.sky_view_built == Some(key) {
            return;
        }
        let s = &self.settings;
        let mut b = Bytes::default();
        atmosphere_bytes(&mut b, &key.atmosphere);
        b.u32s(&[
            s.transmittance_steps,
            s.multiple_scattering_directions,
            s.multiple_scattering_steps,
            s.sky_view_steps,
        ]);
        b.f32s(&[key.camera_altitude, key.cos_sun_zenith, 0.0, 0.0]);
        b.f32s(&[s.terms[0], s.terms[1], s.terms[2], 0.0]);
        debug_assert_eq!(b.0.len() as u64, LUT_UNIFORM_BYTES);
        queue.write_buffer(&self.uniform, 0, &b.0);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("sky tables"),
        });
        let stale = if atmosphere_stale {
            &self.builds[..]
        } else {
            &self.builds[2..]
        };
        for build in stale {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("sky tables"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&build.pipeline);
            pass.set_bind_group(0, &build.group, &[]);
            pass.dispatch_workgroups(build.groups[0], build.groups[1], 1);
        }
        queue.submit([encoder.finish()]);
        self.atmosphere_built = Some(key.atmosphere);
        self.sky_view_built = Some(key);
    }
}
