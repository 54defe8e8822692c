//! Material textures on the GPU: sRGB or linear RGBA8 with a full mip chain built on the
//! CPU (averaged in linear light for sRGB textures), and the 1x1 defaults for missing maps.

use kiln_scene::texture::{ColorSpace, Texture};
use wgpu::util::DeviceExt;

fn to_linear(c: u8) -> f32 {
    let s = f32::from(c) / 255.0;
    if s <= 0.04045 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

fn to_srgb(l: f32) -> u8 {
    let l = l.clamp(0.0, 1.0);
    let s = if l <= 0.003_130_8 {
        l * 12.92
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

/// The next mip level: each texel the average of up to 2x2 texels of the level above.
pub fn downsample(rgba: &[u8], width: u32, height: u32, srgb: bool) -> (Vec<u8>, u32, u32) {
    let (w, h) = ((width / 2).max(1), (height / 2).max(1));
    let mut out = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            for c in 0..4 {
                let mut sum = 0.0;
                let mut n = 0.0;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let sx = (2 * x + dx).min(width - 1);
                    let sy = (2 * y + dy).min(height - 1);
                    let v = rgba[((sy * width + sx) * 4 + c) as usize];
                    sum += if srgb && c < 3 {
                        to_linear(v)
                    } else {
                        f32::from(v) / 255.0
                    };
                    n += 1.0;
                }
                let avg = sum / n;
                out.push(if srgb && c < 3 {
                    to_srgb(avg)
                } else {
                    (avg * 255.0 + 0.5) as u8
                });
            }
        }
    }
    (out, w, h)
}

pub fn upload(device: &wgpu::Device, queue: &wgpu::Queue, t: &Texture) -> wgpu::TextureView {
    let srgb = t.color_space == ColorSpace::Srgb;
    let format = if srgb {
        wgpu::TextureFormat::Rgba8UnormSrgb
    } else {
        wgpu::TextureFormat::Rgba8Unorm
    };
    let mips = 32 - t.width.max(t.height).max(1).leading_zeros();
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&t.name),
        size: wgpu::Extent3d {
            width: t.width,
            height: t.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: mips,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let (mut data, mut w, mut h) = (t.rgba8.clone(), t.width, t.height);
    for level in 0..mips {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        if level + 1 < mips {
            (data, w, h) = downsample(&data, w, h, srgb);
        }
    }
    texture.create_view(&Default::default())
}

/// A 1x1 texture of one value, for material maps and pass inputs that are absent.
pub fn solid(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    format: wgpu::TextureFormat,
    texel: &[u8],
) -> wgpu::TextureView {
    solid_as(
        device,
        queue,
        label,
        format,
        texel,
        wgpu::TextureViewDimension::D2,
    )
}

/// A 1x1 depth texture viewed as `dimension`, for a depth binding with no map. A depth
/// texture cannot be written from the CPU, so it holds what wgpu zeroes it to; a shader
/// learns from elsewhere that there is no map (a cascade count of 0).
pub fn blank_depth(
    device: &wgpu::Device,
    label: &str,
    dimension: wgpu::TextureViewDimension,
) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: 1,
                height: 1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Depth32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
        .create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(dimension),
            ..Default::default()
        })
}

/// A texture of one texel (per layer: 6 for cubes) holding `texel`, viewed as `dimension`:
/// a stand-in for an input a binding of that dimension lacks.
pub fn solid_as(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    format: wgpu::TextureFormat,
    texel: &[u8],
    dimension: wgpu::TextureViewDimension,
) -> wgpu::TextureView {
    use wgpu::TextureViewDimension as V;
    let (texture_dimension, layers) = match dimension {
        V::D1 => (wgpu::TextureDimension::D1, 1),
        V::D3 => (wgpu::TextureDimension::D3, 1),
        V::Cube | V::CubeArray => (wgpu::TextureDimension::D2, 6),
        V::D2 | V::D2Array => (wgpu::TextureDimension::D2, 1),
    };
    let data: Vec<u8> = texel.repeat(layers as usize);
    device
        .create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: 1,
                    height: 1,
                    depth_or_array_layers: layers,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: texture_dimension,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            &data,
        )
        .create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(dimension),
            ..Default::default()
        })
}

/// IEEE single to half precision, rounding to nearest; out-of-range values become infinity.
pub fn f32_to_f16(v: f32) -> u16 {
    let bits = v.to_bits();
    let sign = ((bits >> 16) & 0x8000) as u16;
    let exp = ((bits >> 23) & 0xff) as i32;
    let mant = bits & 0x7f_ffff;
    if exp == 0xff {
        return sign | 0x7c00 | if mant != 0 { 0x200 } else { 0 };
    }
    let e = exp - 127 + 15;
    if e >= 31 {
        return sign | 0x7c00;
    }
    if e <= 0 {
        if e < -10 {
            return sign;
        }
        let m = (mant | 0x80_0000) >> (1 - e);
        return sign | ((m + 0x1000) >> 13) as u16;
    }
    let rounded = ((e as u32) << 10 | (mant >> 13)) + ((mant >> 12) & 1);
    sign | rounded as u16
}

/// One level's texels as Rgba16Float bytes, alpha 1.
pub fn half_texels(level: &super::ibl::MipLevel) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(level.rgb.len() * 8);
    for t in &level.rgb {
        for c in [t[0], t[1], t[2], 1.0] {
            bytes.extend_from_slice(&f32_to_f16(c).to_le_bytes());
        }
    }
    bytes
}

/// Equirectangular levels (the box mips, the specular chain, or the one-level irradiance map) as a
/// filterable Rgba16Float texture with one mip per level.
pub fn environment(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    levels: &[super::ibl::MipLevel],
) -> wgpu::TextureView {
    let bytes: Vec<u8> = levels.iter().flat_map(half_texels).collect();
    device
        .create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some("environment"),
                size: wgpu::Extent3d {
                    width: levels[0].width,
                    height: levels[0].height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: levels.len() as u32,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba16Float,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            &bytes,
        )
        .create_view(&Default::default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halves_round_trip() {
        for v in [0.0f32, 1.0, -2.0, 0.5, 65504.0, 1e-5, 7.1e4, 0.333_251_95] {
            let back = crate::readback::f16_to_f32(f32_to_f16(v));
            let expected = if v > 65504.0 { f32::INFINITY } else { v };
            assert!(
                (back - expected).abs() <= expected.abs() * 1e-3 + 1e-7 || back == expected,
                "{v} -> {back}"
            );
        }
    }

    #[test]
    fn srgb_mips_average_in_linear_light() {
        // Black and white average to linear 0.5, which is sRGB 188, not 128.
        let (m, w, h) = downsample(&[0, 0, 0, 255, 255, 255, 255, 255], 2, 1, true);
        assert_eq!((w, h), (1, 1));
        assert_eq!(m, [188, 188, 188, 255]);
        let (m, _, _) = downsample(&[0, 0, 0, 0, 255, 255, 255, 255], 2, 1, false);
        assert_eq!(m, [128, 128, 128, 128]);
    }
}
