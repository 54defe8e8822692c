//! Packing f32 and u32 data into the little-endian bytes GPU buffers hold.

#[derive(Default)]
pub struct Bytes(pub Vec<u8>);

impl Bytes {
    pub fn f32s(&mut self, values: &[f32]) -> &mut Self {
        for v in values {
            self.0.extend_from_slice(&v.to_le_bytes());
        }
        self
    }

    pub fn u32s(&mut self, values: &[u32]) -> &mut Self {
        for v in values {
            self.0.extend_from_slice(&v.to_le_bytes());
        }
        self
    }

    pub fn mat4(&mut self, m: glam::Mat4) -> &mut Self {
        self.f32s(&m.to_cols_array())
    }

    pub fn vec4(&mut self, v: glam::Vec4) -> &mut Self {
        self.f32s(&v.to_array())
    }

    /// Pads to a multiple of `align` bytes.
    pub fn align(&mut self, align: usize) -> &mut Self {
        while !self.0.len().is_multiple_of(align) {
            self.0.push(0);
        }
        self
    }
}
