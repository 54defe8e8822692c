//! `copy`: one texture or buffer into another of the same size and format.

use crate::pass::{CreateContext, PassImpl, Recorder};
use crate::resources::Bound;
use kiln_graph::desc::Access;
use kiln_graph::plan::PlannedPass;

struct Copy {
    src: String,
    dst: String,
}

pub fn create(_: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let find = |access| {
        pass.accesses
            .iter()
            .find(|a| a.access == access)
            .map(|a| a.resource.to_string())
    };
    match (find(Access::CopySrc), find(Access::CopyDst)) {
        (Some(src), Some(dst)) => Ok(Box::new(Copy { src, dst })),
        _ => Err("a copy pass needs a CopySrc read and a CopyDst write".into()),
    }
}

impl PassImpl for Copy {
    fn record(&self, _: &PlannedPass, rec: &mut Recorder<'_>) {
        match (rec.resource(&self.src), rec.resource(&self.dst)) {
            (Some(Bound::Texture { texture: s, .. }), Some(Bound::Texture { texture: d, .. })) => {
                rec.encoder
                    .copy_texture_to_texture(s.as_image_copy(), d.as_image_copy(), s.size());
            }
            (
                Some(Bound::Buffer {
                    buffer: s,
                    offset: so,
                    size,
                }),
                Some(Bound::Buffer {
                    buffer: d,
                    offset: doff,
                    ..
                }),
            ) => {
                rec.encoder.copy_buffer_to_buffer(s, so, d, doff, size);
            }
            _ => unreachable!("the compiler checked that copy endpoints match"),
        }
    }
}
