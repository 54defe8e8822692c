//! A plan against the device it is to run on. The compiler checks sizes against a limits
//! profile (`--limits`); the device may allow less, so before anything is created each
//! texture and the buffer arena are held against the device's own limits, and every
//! resource that does not fit is named.

use kiln_graph::plan::{Plan, ResourceShape};

/// Every resource of `plan` that `limits` does not allow, with why.
pub fn exceeding(plan: &Plan, limits: &wgpu::Limits) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for r in &plan.resources {
        match &r.desc {
            ResourceShape::Texture {
                width,
                height,
                depth_or_layers,
                dimension,
                ..
            } => {
                let is_3d = *dimension == wgpu::TextureDimension::D3;
                let largest = (*width).max(*height);
                let (max_side, what) = if is_3d {
                    (limits.max_texture_dimension_3d, "3D")
                } else {
                    (limits.max_texture_dimension_2d, "2D")
                };
                if largest > max_side || (is_3d && *depth_or_layers > max_side) {
                    out.push((
                        r.name.to_string(),
                        format!(
                            "{width}x{height}x{depth_or_layers} is past this device's largest {what} texture side, {max_side}"
                        ),
                    ));
                }
                if !is_3d && *depth_or_layers > limits.max_texture_array_layers {
                    out.push((
                        r.name.to_string(),
                        format!(
                            "{depth_or_layers} layers are past this device's {} array layers",
                            limits.max_texture_array_layers
                        ),
                    ));
                }
            }
            ResourceShape::Buffer { size, .. } => {
                if *size > limits.max_buffer_size {
                    out.push((
                        r.name.to_string(),
                        format!(
                            "{size} bytes are past this device's largest buffer, {} bytes",
                            limits.max_buffer_size
                        ),
                    ));
                }
            }
        }
    }
    if plan.buffer_arena_bytes > limits.max_buffer_size {
        out.push((
            "(transient buffer arena)".to_string(),
            format!(
                "{} bytes are past this device's largest buffer, {} bytes",
                plan.buffer_arena_bytes, limits.max_buffer_size
            ),
        ));
    }
    out
}
