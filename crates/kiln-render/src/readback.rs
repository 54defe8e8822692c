//! Reading textures back to the CPU: raw texels, and conversion to 8-bit RGBA for PNG.

use crate::Gpu;

/// One mip level of one layer, tightly packed (no row padding).
pub struct TexelImage {
    pub width: u32,
    pub height: u32,
    pub format: wgpu::TextureFormat,
    pub bytes: Vec<u8>,
}

#[derive(Debug)]
pub enum ReadbackError {
    UnsupportedFormat(wgpu::TextureFormat),
    /// A texel outside mip 0.
    OutOfBounds {
        x: u32,
        y: u32,
        width: u32,
        height: u32,
    },
    Map(String),
}

impl std::fmt::Display for ReadbackError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadbackError::UnsupportedFormat(fmt) => write!(f, "cannot read back {fmt:?} textures"),
            ReadbackError::OutOfBounds {
                x,
                y,
                width,
                height,
            } => write!(
                f,
                "texel ({x}, {y}) is outside the {width}x{height} texture"
            ),
            ReadbackError::Map(e) => write!(f, "reading the texture back failed: {e}"),
        }
    }
}

impl std::error::Error for ReadbackError {}

/// Copy mip 0, layer 0 of a texture (which needs `COPY_SRC`) into CPU memory.
pub fn read_texture(gpu: &Gpu, texture: &wgpu::Texture) -> Result<TexelImage, ReadbackError> {
    read_region(gpu, texture, (0, 0), (texture.width(), texture.height()))
}

/// The value of texel (`x`, `y`) of mip 0, layer 0, as `texel_decode` decodes it (sRGB
/// decoded to linear, integers as they are, one channel as (r, r, r, 1)), for a readout
/// under the cursor. It copies that texel alone, except from depth or stencil formats,
/// which wgpu copies only whole.
pub fn pixel_value(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    x: u32,
    y: u32,
) -> Result<[f64; 4], ReadbackError> {
    let format = texture.format();
    if x >= texture.width() || y >= texture.height() {
        return Err(ReadbackError::OutOfBounds {
            x,
            y,
            width: texture.width(),
            height: texture.height(),
        });
    }
    let (origin, size) = if format.is_depth_stencil_format() {
        ((0, 0), (texture.width(), texture.height()))
    } else {
        ((x, y), (1, 1))
    };
    let image = read_region(gpu, texture, origin, size)?;
    let texel = format
        .block_copy_size(None)
        .ok_or(ReadbackError::UnsupportedFormat(format))? as usize;
    let at = ((y - origin.1) * image.width + (x - origin.0)) as usize * texel;
    crate::texel_decode::decode_texel_f64(format, &image.bytes[at..at + texel])
        .ok_or(ReadbackError::UnsupportedFormat(format))
}

/// Copy the texels `origin..origin + size` of mip 0, layer 0 into CPU memory.
fn read_region(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    origin: (u32, u32),
    (width, height): (u32, u32),
) -> Result<TexelImage, ReadbackError> {
    let format = texture.format();
    let texel = format
        .block_copy_size(None)
        .ok_or(ReadbackError::UnsupportedFormat(format))?;
    let row = width * texel;
    // Buffer rows must be multiples of 256 bytes.
    let padded =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("kiln readback"),
        size: u64::from(padded) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("kiln readback"),
        });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d {
                x: origin.0,
                y: origin.1,
                z: 0,
            },
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([encoder.finish()]);
    map_for_reading(gpu, &buffer)?;
    let mapped = buffer
        .get_mapped_range(..)
        .map_err(|e| ReadbackError::Map(e.to_string()))?;
    let mut bytes = Vec::with_capacity((row * height) as usize);
    for y in 0..height as usize {
        let start = y * padded as usize;
        bytes.extend_from_slice(&mapped[start..start + row as usize]);
    }
    drop(mapped);
    buffer.unmap();
    Ok(TexelImage {
        width,
        height,
        format,
        bytes,
    })
}

/// Copy `size` bytes from `offset` of a buffer (which needs `COPY_SRC`) into CPU memory.
pub fn read_buffer(
    gpu: &Gpu,
    source: &wgpu::Buffer,
    offset: u64,
    size: u64,
) -> Result<Vec<u8>, ReadbackError> {
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("kiln buffer readback"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("kiln buffer readback"),
        });
    encoder.copy_buffer_to_buffer(source, offset, &buffer, 0, size);
    gpu.queue.submit([encoder.finish()]);
    map_for_reading(gpu, &buffer)?;
    let bytes = buffer
        .get_mapped_range(..)
        .map_err(|e| ReadbackError::Map(e.to_string()))?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// Map a buffer whose copy was submitted, waiting for the device.
fn map_for_reading(gpu: &Gpu, buffer: &wgpu::Buffer) -> Result<(), ReadbackError> {
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| ReadbackError::Map(e.to_string()))?;
    rx.recv()
        .map_err(|e| ReadbackError::Map(e.to_string()))?
        .map_err(|e| ReadbackError::Map(e.to_string()))?;
    Ok(())
}

/// IEEE half to single precision.
pub fn f16_to_f32(h: u16) -> f32 {
    let sign = u32::from(h >> 15) << 31;
    let exp = u32::from((h >> 10) & 0x1f);
    let mant = u32::from(h & 0x3ff);
    let bits = match (exp, mant) {
        (0, 0) => sign,
        (0, m) => {
            // Subnormal: normalize.
            let shift = m.leading_zeros() - 21;
            sign | ((113 - shift) << 23) | ((m << shift) & 0x3ff) << 13
        }
        (31, 0) => sign | 0x7f80_0000,
        (31, m) => sign | 0x7f80_0000 | (m << 13),
        (e, m) => sign | ((e + 112) << 23) | (m << 13),
    };
    f32::from_bits(bits)
}

fn srgb_encode(linear: f32) -> u8 {
    let c = if linear.is_nan() {
        0.0
    } else {
        linear.clamp(0.0, 1.0)
    };
    let s = if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

impl TexelImage {
    /// Linear RGBA floats at full precision, as written to EXR.
    pub fn to_rgba_f32(&self) -> Result<Vec<f32>, ReadbackError> {
        let texels = crate::texel_decode::decode_texels(self.format, &self.bytes)
            .ok_or(ReadbackError::UnsupportedFormat(self.format))?;
        Ok(texels.into_iter().flatten().collect())
    }

    /// 8-bit RGBA as stored in a PNG. 8-bit RGBA formats keep their bytes; every other
    /// format is decoded (`texel_decode`), clamped to 0..1 and sRGB-encoded.
    pub fn to_rgba8(&self) -> Result<Vec<u8>, ReadbackError> {
        use wgpu::TextureFormat as F;
        let n = (self.width * self.height) as usize;
        let mut out = Vec::with_capacity(n * 4);
        match self.format {
            F::Rgba8Unorm | F::Rgba8UnormSrgb => out.extend_from_slice(&self.bytes),
            F::Bgra8Unorm | F::Bgra8UnormSrgb => {
                for p in self.bytes.chunks_exact(4) {
                    out.extend_from_slice(&[p[2], p[1], p[0], p[3]]);
                }
            }
            other => {
                let texels = crate::texel_decode::decode_texels(other, &self.bytes)
                    .ok_or(ReadbackError::UnsupportedFormat(other))?;
                for [r, g, b, a] in texels {
                    out.extend_from_slice(&[
                        srgb_encode(r),
                        srgb_encode(g),
                        srgb_encode(b),
                        (a.clamp(0.0, 1.0) * 255.0 + 0.5) as u8,
                    ]);
                }
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_floats_convert_exactly() {
        assert_eq!(f16_to_f32(0x3c00), 1.0);
        assert_eq!(f16_to_f32(0xc000), -2.0);
        assert_eq!(f16_to_f32(0x7bff), 65504.0);
        assert_eq!(f16_to_f32(0x0001), 2f32.powi(-24));
        // A subnormal with several mantissa bits: 168 * 2^-24.
        assert_eq!(f16_to_f32(0x00a8), 168.0 * 2f32.powi(-24));
        assert!(f16_to_f32(0x7c00).is_infinite() && f16_to_f32(0x7e00).is_nan());
        assert_eq!(f16_to_f32(0x3555), 0.333_251_95);
    }

    #[test]
    fn srgb_encoding_endpoints() {
        assert_eq!(srgb_encode(0.0), 0);
        assert_eq!(srgb_encode(1.0), 255);
        assert_eq!(srgb_encode(f32::NAN), 0);
        assert_eq!(srgb_encode(0.214_041_14), 128);
    }
}
