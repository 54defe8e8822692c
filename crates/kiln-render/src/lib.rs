//! Kiln's executor on wgpu: it selects a device, realizes a plan's physical resources, and
//! reads results back. Everything the GPU does is driven by a `kiln_graph::Plan`.

pub mod device;
pub mod readback;
pub mod realize;
pub mod texture_bytes;
pub mod timing;

pub use device::{Gpu, GpuError};
pub use realize::{Realization, RealizeStats};
