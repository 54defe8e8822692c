//! Headless device selection. `WGPU_BACKEND` and `WGPU_ADAPTER_NAME` choose the backend and
//! the adapter; timestamp queries are enabled where the adapter has them.

use std::fmt;

/// A device and its queue, with what was learnt about the adapter.
pub struct Gpu {
    /// The instance the adapter came from: a window's surface (the editor's) is made from it
    /// so that the window and the executor share one device.
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    /// Whether passes can be timed with timestamp queries.
    pub timestamps: bool,
    /// Shader modules made on this device, by source.
    pub modules: crate::module_cache::ModuleCache,
    /// Errors no scope captured, and the device's loss.
    pub health: crate::device_health::DeviceHealth,
    /// Image-based lighting prepared on this device, by environment map.
    pub environments: crate::scene_gpu::ibl_cache::EnvironmentCache,
    /// The cloud noise textures, generated on this device the first time a scene has
    /// clouds.
    pub cloud_noise: crate::cloud_noise::CloudNoiseCache,
}

#[derive(Debug)]
pub enum GpuError {
    /// No adapter matched (or none exists): the message says what was asked for.
    NoAdapter(String),
    Device(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(why) => write!(
                f,
                "no GPU adapter found ({why}); install a driver, or the software Vulkan driver \
                 (`apt-get install mesa-vulkan-drivers`), or change WGPU_BACKEND / WGPU_ADAPTER_NAME"
            ),
            GpuError::Device(why) => write!(f, "the GPU adapter refused to create a device: {why}"),
        }
    }
}

impl std::error::Error for GpuError {}

impl Gpu {
    /// A device with no window. Blocks until the adapter answers.
    pub fn headless() -> Result<Gpu, GpuError> {
        pollster::block_on(Self::headless_async(None))
    }

    /// A device with no window and exactly `limits` (lower than the adapter's), to run a
    /// plan as a smaller device would.
    pub fn headless_with_limits(limits: wgpu::Limits) -> Result<Gpu, GpuError> {
        pollster::block_on(Self::headless_async(Some(limits)))
    }

    async fn headless_async(limits: Option<wgpu::Limits>) -> Result<Gpu, GpuError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = wgpu::util::initialize_adapter_from_env_or_default(&instance, None)
            .await
            .map_err(|e| {
                let asked = match (
                    std::env::var("WGPU_BACKEND"),
                    std::env::var("WGPU_ADAPTER_NAME"),
                ) {
                    (Err(_), Err(_)) => "any backend, any adapter".to_string(),
                    (b, a) => format!(
                        "WGPU_BACKEND={}, WGPU_ADAPTER_NAME={}",
                        b.unwrap_or_else(|_| "any".into()),
                        a.unwrap_or_else(|_| "any".into())
                    ),
                };
                GpuError::NoAdapter(format!("{asked}: {e}"))
            })?;
        let info = adapter.get_info();
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let mut required_features = wgpu::Features::empty();
        if timestamps {
            required_features |= wgpu::Features::TIMESTAMP_QUERY;
        }
        // Passes that clip geometry in front of the shadow near plane use unclipped depth.
        if adapter
            .features()
            .contains(wgpu::Features::DEPTH_CLIP_CONTROL)
        {
            required_features |= wgpu::Features::DEPTH_CLIP_CONTROL;
        }
        let required_limits =
            limits.unwrap_or_else(|| wgpu::Limits::default().using_resolution(adapter.limits()));
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("kiln"),
                required_features,
                required_limits,
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::Device(e.to_string()))?;
        let health = crate::device_health::DeviceHealth::watch(&device);
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            info,
            timestamps,
            modules: Default::default(),
            health,
            environments: Default::default(),
            cloud_noise: Default::default(),
        })
    }

    /// What this device accepts, for compiling against it (`--limits adapter`): its limits,
    /// its features, and each format's features as wgpu validates them on it. The device
    /// does not ask for adapter-specific format features, so wgpu holds it to the formats'
    /// guaranteed features under the device's features, and so does the profile.
    pub fn profile(&self) -> kiln_graph::device_profile::AdapterProfile {
        let features = self.device.features();
        kiln_graph::device_profile::AdapterProfile {
            name: self.describe(),
            limits: self.device.limits(),
            features,
            formats: kiln_graph::formats::FORMATS
                .iter()
                .map(|&f| (f, f.guaranteed_format_features(features)))
                .collect(),
        }
    }

    /// "llvmpipe (Vulkan, Cpu)".
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.info.name, self.info.backend, self.info.device_type
        )
    }
}
