//! `copy`: one texture or buffer into another of the same size and format.

use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, PassImpl, RecordContext};
use crate::resources::Bound;
use kiln_graph::desc::Access;
use kiln_graph::plan::PlannedPass;

enum Copy {
    Texture {
        src: wgpu::Texture,
        dst: wgpu::Texture,
    },
    Buffer {
        src: wgpu::Buffer,
        src_offset: u64,
        dst: wgpu::Buffer,
        dst_offset: u64,
        size: u64,
    },
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let find = |access| {
        pass.accesses
            .iter()
            .find(|a| a.access == access)
            .and_then(|a| ctx.resource(&a.resource))
    };
    match (find(Access::CopySrc), find(Access::CopyDst)) {
        (Some(Bound::Texture { texture: s, .. }), Some(Bound::Texture { texture: d, .. })) => {
            Ok(Box::new(Copy::Texture {
                src: s.clone(),
                dst: d.clone(),
            }))
        }
        (
            Some(Bound::Buffer {
                buffer: src,
                offset: src_offset,
                size,
            }),
            Some(Bound::Buffer {
                buffer: dst,
                offset: dst_offset,
                ..
            }),
        ) => Ok(Box::new(Copy::Buffer {
            src: src.clone(),
            src_offset,
            dst: dst.clone(),
            dst_offset,
            size,
        })),
        _ => Err("a copy pass needs a CopySrc read and a CopyDst write of the same type".into()),
    }
}

impl PassImpl for Copy {
    fn record<'a>(&'a self, _: &'a PlannedPass, _: &RecordContext<'a>, out: &mut Commands<'a>) {
        out.push(match self {
            Copy::Texture { src, dst } => Command::CopyTexture { src, dst },
            Copy::Buffer {
                src,
                src_offset,
                dst,
                dst_offset,
                size,
            } => Command::CopyBuffer {
                src,
                src_offset: *src_offset,
                dst,
                dst_offset: *dst_offset,
                size: *size,
            },
        });
    }
}
