//! Texels of any uncompressed color or depth format as linear RGBA floats, for EXR dumps
//! and for showing formats that are not 8-bit RGBA. sRGB formats are decoded to linear;
//! integer formats keep their integer values; one channel becomes grey (r, r, r, 1) and two
//! channels (r, g, 0, 1).

use crate::readback::f16_to_f32;
use wgpu::TextureFormat as F;

#[derive(Clone, Copy)]
enum Scalar {
    Unorm,
    Snorm,
    Uint,
    Sint,
    Float,
}

/// Channel count, bytes per channel and how each channel is stored, for the formats made
/// of whole-byte channels.
fn layout(format: F) -> Option<(usize, usize, Scalar)> {
    use Scalar::*;
    Some(match format {
        F::R8Unorm => (1, 1, Unorm),
        F::R8Snorm => (1, 1, Snorm),
        F::R8Uint | F::Stencil8 => (1, 1, Uint),
        F::R8Sint => (1, 1, Sint),
        F::Rg8Unorm => (2, 1, Unorm),
        F::Rg8Snorm => (2, 1, Snorm),
        F::Rg8Uint => (2, 1, Uint),
        F::Rg8Sint => (2, 1, Sint),
        F::Rgba8Unorm | F::Rgba8UnormSrgb | F::Bgra8Unorm | F::Bgra8UnormSrgb => (4, 1, Unorm),
        F::Rgba8Snorm => (4, 1, Snorm),
        F::Rgba8Uint => (4, 1, Uint),
        F::Rgba8Sint => (4, 1, Sint),
        F::R16Unorm | F::Depth16Unorm => (1, 2, Unorm),
        F::R16Snorm => (1, 2, Snorm),
        F::R16Uint => (1, 2, Uint),
        F::R16Sint => (1, 2, Sint),
        F::R16Float => (1, 2, Float),
        F::Rg16Unorm => (2, 2, Unorm),
        F::Rg16Snorm => (2, 2, Snorm),
        F::Rg16Uint => (2, 2, Uint),
        F::Rg16Sint => (2, 2, Sint),
        F::Rg16Float => (2, 2, Float),
        F::Rgba16Unorm => (4, 2, Unorm),
        F::Rgba16Snorm => (4, 2, Snorm),
        F::Rgba16Uint => (4, 2, Uint),
        F::Rgba16Sint => (4, 2, Sint),
        F::Rgba16Float => (4, 2, Float),
        F::R32Uint => (1, 4, Uint),
        F::R32Sint => (1, 4, Sint),
        F::R32Float | F::Depth32Float => (1, 4, Float),
        F::Rg32Uint => (2, 4, Uint),
        F::Rg32Sint => (2, 4, Sint),
        F::Rg32Float => (2, 4, Float),
        F::Rgba32Uint => (4, 4, Uint),
        F::Rgba32Sint => (4, 4, Sint),
        F::Rgba32Float => (4, 4, Float),
        _ => return None,
    })
}

/// One channel's value, in f64 so that 32-bit integers stay exact (`decode_texel_f64`).
/// Each f32 the decoding below makes from it is the one computed in f32 directly: the
/// conversions are exact, and a quotient by 255 or 65535 rounds to the same f32.
fn scalar(bytes: &[u8], kind: Scalar) -> f64 {
    match (bytes.len(), kind) {
        (1, Scalar::Unorm) => f64::from(bytes[0]) / 255.0,
        (1, Scalar::Snorm) => (f64::from(bytes[0] as i8) / 127.0).max(-1.0),
        (1, Scalar::Uint) => f64::from(bytes[0]),
        (1, Scalar::Sint) => f64::from(bytes[0] as i8),
        (2, kind) => {
            let v = u16::from_le_bytes([bytes[0], bytes[1]]);
            match kind {
                Scalar::Unorm => f64::from(v) / 65535.0,
                Scalar::Snorm => (f64::from(v as i16) / 32767.0).max(-1.0),
                Scalar::Uint => f64::from(v),
                Scalar::Sint => f64::from(v as i16),
                Scalar::Float => f64::from(f16_to_f32(v)),
            }
        }
        (4, kind) => {
            let v = u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]);
            match kind {
                Scalar::Float => f64::from(f32::from_bits(v)),
                Scalar::Uint => f64::from(v),
                Scalar::Sint => f64::from(v as i32),
                Scalar::Unorm => f64::from(v) / f64::from(u32::MAX),
                Scalar::Snorm => (f64::from(v as i32) / f64::from(i32::MAX)).max(-1.0),
            }
        }
        _ => 0.0,
    }
}

/// One texel's channels as stored (sRGB still encoded), widened to four as
/// `decode_texels` documents.
fn stored_channels(t: &[u8], channels: usize, size: usize, kind: Scalar, bgra: bool) -> [f64; 4] {
    let c = |i: usize| scalar(&t[i * size..(i + 1) * size], kind);
    let mut rgba = match channels {
        1 => [c(0), c(0), c(0), 1.0],
        2 => [c(0), c(1), 0.0, 1.0],
        _ => [c(0), c(1), c(2), c(3)],
    };
    if bgra {
        rgba.swap(0, 2);
    }
    rgba
}

pub fn srgb_to_linear(s: f32) -> f32 {
    if s <= 0.040_45 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

/// An unsigned float of `mantissa_bits` mantissa bits and a 5-bit exponent (bias 15), as
/// packed into Rg11b10Ufloat.
fn small_ufloat(bits: u32, mantissa_bits: u32) -> f32 {
    let mantissa = bits & ((1 << mantissa_bits) - 1);
    let exponent = (bits >> mantissa_bits) & 0x1f;
    let m = mantissa as f32 / (1u32 << mantissa_bits) as f32;
    match exponent {
        0 => m * 2f32.powi(-14),
        31 if mantissa == 0 => f32::INFINITY,
        31 => f32::NAN,
        e => (1.0 + m) * 2f32.powi(e as i32 - 15),
    }
}

fn packed(format: F, v: u32) -> Option<[f32; 4]> {
    let field = |shift: u32, bits: u32| (v >> shift) & ((1 << bits) - 1);
    Some(match format {
        F::Rgb10a2Unorm => [
            field(0, 10) as f32 / 1023.0,
            field(10, 10) as f32 / 1023.0,
            field(20, 10) as f32 / 1023.0,
            field(30, 2) as f32 / 3.0,
        ],
        F::Rgb10a2Uint => [0, 10, 20, 30].map(|s| field(s, if s == 30 { 2 } else { 10 }) as f32),
        F::Rg11b10Ufloat => [
            small_ufloat(field(0, 11), 6),
            small_ufloat(field(11, 11), 6),
            small_ufloat(field(22, 10), 5),
            1.0,
        ],
        F::Rgb9e5Ufloat => {
            let scale = 2f32.powi(field(27, 5) as i32 - 15 - 9);
            [
                field(0, 9) as f32 * scale,
                field(9, 9) as f32 * scale,
                field(18, 9) as f32 * scale,
                1.0,
            ]
        }
        _ => return None,
    })
}

/// Every texel of `bytes` (tightly packed, in `format`) as linear RGBA; `None` for a format
/// this cannot decode.
pub fn decode_texels(format: F, bytes: &[u8]) -> Option<Vec<[f32; 4]>> {
    if let Some((channels, size, kind)) = layout(format) {
        let srgb = matches!(format, F::Rgba8UnormSrgb | F::Bgra8UnormSrgb);
        let bgra = matches!(format, F::Bgra8Unorm | F::Bgra8UnormSrgb);
        let texels = bytes.chunks_exact(channels * size).map(|t| {
            let mut rgba = stored_channels(t, channels, size, kind, bgra).map(|v| v as f32);
            if srgb {
                for v in &mut rgba[..3] {
                    *v = srgb_to_linear(*v);
                }
            }
            rgba
        });
        return Some(texels.collect());
    }
    packed(format, 0)?;
    bytes
        .chunks_exact(4)
        .map(|t| packed(format, u32::from_le_bytes([t[0], t[1], t[2], t[3]])))
        .collect()
}

/// The first texel of `bytes` as `decode_texels` decodes it, in f64: 32-bit integer
/// channels keep every bit, which f32 cannot. `None` for a format this cannot decode.
pub fn decode_texel_f64(format: F, bytes: &[u8]) -> Option<[f64; 4]> {
    if let Some((channels, size, kind)) = layout(format) {
        let t = bytes.get(..channels * size)?;
        let bgra = matches!(format, F::Bgra8Unorm | F::Bgra8UnormSrgb);
        let mut rgba = stored_channels(t, channels, size, kind, bgra);
        if matches!(format, F::Rgba8UnormSrgb | F::Bgra8UnormSrgb) {
            for v in &mut rgba[..3] {
                *v = f64::from(srgb_to_linear(*v as f32));
            }
        }
        return Some(rgba);
    }
    let t = bytes.get(..4)?;
    packed(format, u32::from_le_bytes([t[0], t[1], t[2], t[3]])).map(|c| c.map(f64::from))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_byte_formats() {
        assert_eq!(
            decode_texels(F::Rgba8Unorm, &[255, 0, 51, 255]).unwrap(),
            [[1.0, 0.0, 0.2, 1.0]]
        );
        // sRGB 188 is linear 0.5 within the 8-bit step.
        let s = decode_texels(F::Rgba8UnormSrgb, &[188, 0, 255, 128]).unwrap()[0];
        assert!((s[0] - 0.5).abs() < 0.003 && s[2] == 1.0 && (s[3] - 128.0 / 255.0).abs() < 1e-6);
        assert_eq!(
            decode_texels(F::Bgra8Unorm, &[255, 0, 0, 255]).unwrap(),
            [[0.0, 0.0, 1.0, 1.0]]
        );
        assert_eq!(
            decode_texels(F::R8Snorm, &[0x80, 0x7f]).unwrap(),
            [[-1.0, -1.0, -1.0, 1.0], [1.0, 1.0, 1.0, 1.0]]
        );
        let mut half = Vec::new();
        for h in [0x3c00u16, 0xc000, 0x7c00, 0x0000] {
            half.extend_from_slice(&h.to_le_bytes());
        }
        let h = decode_texels(F::Rgba16Float, &half).unwrap()[0];
        assert_eq!((h[0], h[1], h[3]), (1.0, -2.0, 0.0));
        assert!(h[2].is_infinite());
        let depth = decode_texels(F::Depth32Float, &0.25f32.to_le_bytes()).unwrap();
        assert_eq!(depth, [[0.25, 0.25, 0.25, 1.0]]);
        assert_eq!(
            decode_texels(F::Rg32Sint, &[0xff, 0xff, 0xff, 0xff, 7, 0, 0, 0]).unwrap(),
            [[-1.0, 7.0, 0.0, 1.0]]
        );
    }

    #[test]
    fn packed_formats() {
        // Rgb9e5: mantissas 256, 128, 0 with exponent 16: 256 * 2^(16-24) = 1.
        let v: u32 = 256 | (128 << 9) | (16 << 27);
        assert_eq!(
            decode_texels(F::Rgb9e5Ufloat, &v.to_le_bytes()).unwrap(),
            [[1.0, 0.5, 0.0, 1.0]]
        );
        // Rg11b10: 1.0 is exponent 15, mantissa 0; 2.0 is exponent 16; b = 0.5, exponent 14.
        let v: u32 = (15 << 6) | ((16 << 6) << 11) | ((14 << 5) << 22);
        assert_eq!(
            decode_texels(F::Rg11b10Ufloat, &v.to_le_bytes()).unwrap(),
            [[1.0, 2.0, 0.5, 1.0]]
        );
        let v: u32 = 1023 | (3 << 30);
        assert_eq!(
            decode_texels(F::Rgb10a2Unorm, &v.to_le_bytes()).unwrap(),
            [[1.0, 0.0, 0.0, 1.0]]
        );
    }

    #[test]
    fn wide_integers_keep_every_bit_in_f64() {
        let v = u32::MAX - 1;
        assert_eq!(
            decode_texel_f64(F::R32Uint, &v.to_le_bytes()).unwrap(),
            [f64::from(v), f64::from(v), f64::from(v), 1.0]
        );
        // f32 cannot hold it: the f32 decoding rounds it up.
        assert_ne!(
            f64::from(decode_texels(F::R32Uint, &v.to_le_bytes()).unwrap()[0][0]),
            f64::from(v)
        );
        let s = decode_texel_f64(F::Rg32Sint, &[0xfe, 0xff, 0xff, 0x7f, 0, 0, 0, 0x80]).unwrap();
        assert_eq!(s, [f64::from(i32::MAX - 1), f64::from(i32::MIN), 0.0, 1.0]);
        assert_eq!(
            decode_texel_f64(F::Rgba8UnormSrgb, &[188, 0, 255, 128]).unwrap()[2],
            1.0
        );
    }

    #[test]
    fn formats_it_cannot_read_are_refused() {
        assert!(decode_texels(F::Depth24Plus, &[0; 4]).is_none());
        assert!(decode_texels(F::Bc1RgbaUnorm, &[0; 8]).is_none());
    }
}
