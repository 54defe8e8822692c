//! A view's uniform buffer and the scene's frame bind group around it. Each executor owns
//! its own (and the shadow pass one per cascade), so two views of one uploaded scene never
//! overwrite each other's camera. The bind group is rebuilt only when the scene re-creates
//! the buffers it shares (`GpuScene::buffers_id`) or another scene is drawn.

use crate::scene_gpu::GpuScene;

/// Large enough for frame.wgsl's `View` (the scene passes' view, not the generic view
/// group's), with room to grow.
const SCENE_VIEW_BYTES: u64 = 512;

pub struct ViewSlot {
    buffer: wgpu::Buffer,
    group: Option<(u64, wgpu::BindGroup)>,
}

impl ViewSlot {
    pub fn new(device: &wgpu::Device, label: &str) -> ViewSlot {
        ViewSlot {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: SCENE_VIEW_BYTES,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            group: None,
        }
    }

    /// Write this frame's uniform, and point the bind group at `scene`'s buffers.
    pub fn write(&mut self, gpu: &crate::Gpu, scene: &GpuScene, uniform: &[u8]) {
        gpu.queue.write_buffer(&self.buffer, 0, uniform);
        if self.group.as_ref().map(|(id, _)| *id) != Some(scene.buffers_id) {
            let group = scene.frame_group(&gpu.device, &self.buffer);
            self.group = Some((scene.buffers_id, group));
        }
    }

    /// The bind group, once `write` has run.
    pub fn group(&self) -> Option<&wgpu::BindGroup> {
        self.group.as_ref().map(|(_, g)| g)
    }
}
