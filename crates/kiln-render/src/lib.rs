//! Kiln's executor on wgpu: it selects a device, realizes a plan's physical resources, and
//! reads results back. Everything the GPU does is driven by a `kiln_graph::Plan`.

pub mod attachments;
pub mod bind_groups;
pub mod buffer_groups;
pub mod capture;
pub mod cascades;
pub mod cloud_noise;
pub mod commands;
pub mod device;
pub mod device_health;
pub mod error;
pub mod executor;
pub mod frustum;
pub mod generic;
pub mod generic_view;
pub mod golden;
pub mod kinds;
pub mod light_grid;
pub mod limits_check;
pub mod module_cache;
pub mod pass;
pub mod pass_key;
pub mod preview;
pub mod readback;
pub mod realize;
pub mod registry;
pub mod resources;
pub mod scene_gpu;
pub mod scene_shaders;
pub mod texel_decode;
pub mod texture_bytes;
pub mod timing;
pub mod view;
pub mod view_slot;

pub use device::{Gpu, GpuError};
pub use error::RenderError;
pub use executor::{Executor, ExecutorInputs, FrameTimes, PassReuse};
pub use realize::{Realization, RealizeStats};
pub use registry::Registry;
pub use view::FrameView;
/// The wgpu this crate is built on, for callers that name its types.
pub use wgpu;
