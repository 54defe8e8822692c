//! The preview conversion against the settings' definition computed on the CPU in f64,
//! for textures uploaded with known values of each sample type (float, unfilterable
//! float, depth, unsigned and signed integers), and the texel readout against the
//! uploaded values.

mod support;

use kiln_render::Gpu;
use kiln_render::preview::{Channel, Preview, PreviewSettings};
use kiln_render::readback::{f16_to_f32, pixel_value, read_texture};
use wgpu::TextureFormat as F;

/// f32 to IEEE half, for values a half holds exactly (checked by converting back).
fn half(v: f32) -> u16 {
    let bits = v.to_bits();
    let sign = ((bits >> 16) & 0x8000) as u16;
    let h = if v == 0.0 {
        sign
    } else {
        let exp = ((bits >> 23) & 0xff) as i32 - 127 + 15;
        assert!((1..31).contains(&exp), "{v} is not a normal half");
        sign | ((exp as u16) << 10) | ((bits >> 13) & 0x3ff) as u16
    };
    assert_eq!(f16_to_f32(h), v, "{v} is not exact in a half");
    h
}

fn upload(gpu: &Gpu, format: F, size: (u32, u32), bytes: &[u8]) -> wgpu::Texture {
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("preview test source"),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_DST
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let texel = format.block_copy_size(None).unwrap();
    gpu.queue.write_texture(
        texture.as_image_copy(),
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size.0 * texel),
            rows_per_image: None,
        },
        texture.size(),
    );
    texture
}

/// The preview of `source` at its own size, as RGBA8 bytes.
fn preview(gpu: &Gpu, p: &Preview, source: &wgpu::Texture, settings: &PreviewSettings) -> Vec<u8> {
    let target = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("preview test target"),
        size: wgpu::Extent3d {
            width: source.width(),
            height: source.height(),
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: F::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    p.convert(&gpu.device, &mut encoder, source, settings, &view)
        .unwrap_or_else(|e| panic!("{e}"));
    gpu.queue.submit([encoder.finish()]);
    read_texture(gpu, &target).unwrap().bytes
}

/// The sRGB transfer function (IEC 61966-2-1), in f64.
fn srgb(c: f64) -> f64 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// What the settings define for texels of value `values` (as the shader reads them: one
/// channel already widened to grey), rounded to 8 bits.
fn expected(values: &[[f64; 4]], s: &PreviewSettings) -> Vec<u8> {
    let (low, high) = (f64::from(s.range.0), f64::from(s.range.1));
    let scale = 2f64.powf(f64::from(s.exposure_ev));
    let byte = |c: f64| {
        let m = ((c * scale - low) / (high - low)).clamp(0.0, 1.0);
        let e = if s.srgb_encode { srgb(m) } else { m };
        (e * 255.0).round() as u8
    };
    values
        .iter()
        .flat_map(|v| {
            let shown = match s.channel {
                Channel::Rgb => [v[0], v[1], v[2]],
                Channel::R => [v[0]; 3],
                Channel::G => [v[1]; 3],
                Channel::B => [v[2]; 3],
                Channel::A => [v[3]; 3],
            };
            [byte(shown[0]), byte(shown[1]), byte(shown[2]), 255]
        })
        .collect()
}

/// Channels that differ from the expectation by more than one step of 255: the GPU's
/// float-to-unorm rounding and its pow may land one step off.
fn off(got: &[u8], want: &[u8]) -> usize {
    assert_eq!(got.len(), want.len());
    got.iter()
        .zip(want)
        .filter(|(g, w)| g.abs_diff(**w) > 1)
        .count()
}

#[test]
fn the_cpu_model_meets_known_srgb_values() {
    // Linear 0.5 is sRGB 0.7354 (188 of 255); 0.21586 is 128 of 255 (IEC 61966-2-1's
    // table); the ends stay.
    let s = PreviewSettings {
        exposure_ev: 0.0,
        channel: Channel::R,
        range: (0.0, 1.0),
        srgb_encode: true,
    };
    let bytes = expected(&[[0.5; 4], [0.215_860_5; 4], [0.0; 4], [1.0; 4]], &s);
    assert_eq!(
        bytes.chunks(4).map(|p| p[0]).collect::<Vec<_>>(),
        [188, 128, 0, 255]
    );
}

#[test]
fn defaults_follow_what_a_format_holds() {
    let of = |f| {
        let s = PreviewSettings::default_for(f);
        (s.range, s.srgb_encode)
    };
    // Stored 8-bit colour shows its bytes: sRGB decoded on load, encoded again.
    assert_eq!(of(F::Rgba8UnormSrgb), ((0.0, 1.0), true));
    // Data: AO, octahedral normals, linear depth.
    assert_eq!(of(F::R8Unorm), ((0.0, 1.0), false));
    assert_eq!(of(F::Rg16Float), ((0.0, 1.0), false));
    assert_eq!(of(F::R32Float), ((0.0, 1.0), false));
    assert_eq!(of(F::Rg8Snorm), ((-1.0, 1.0), false));
    // Scene-linear colour.
    assert_eq!(of(F::Rgba16Float), ((0.0, 1.0), true));
    assert_eq!(of(F::Rg11b10Ufloat), ((0.0, 1.0), true));
    assert_eq!(of(F::Rgba8Uint), ((0.0, 255.0), false));
    assert_eq!(of(F::R32Uint), ((0.0, 65535.0), false));
    assert_eq!(of(F::R8Sint), ((-128.0, 127.0), false));
    assert_eq!(of(F::Depth24PlusStencil8), ((0.0, 1.0), true));
    assert_eq!(of(F::Stencil8), ((0.0, 255.0), false));
}

#[test]
fn half_float_colours_follow_exposure_channel_range_and_encoding() {
    let gpu = support::gpu();
    let p = Preview::new(&gpu.device);
    let values: [[f32; 4]; 8] = [
        [0.0, 0.125, 0.25, 1.0],
        [0.5, 2.0, -0.5, 0.75],
        [4.0, 0.0625, 1.5, 0.0],
        [0.75, 0.375, 0.1875, 0.5],
        [-2.0, 0.03125, 8.0, 0.25],
        [0.015625, 0.9375, 0.625, 1.0],
        [1.0, 1.0, 1.0, 1.0],
        [0.3125, 0.6875, 0.0078125, 0.125],
    ];
    let bytes: Vec<u8> = values
        .iter()
        .flatten()
        .flat_map(|v| half(*v).to_le_bytes())
        .collect();
    let texture = upload(&gpu, F::Rgba16Float, (4, 2), &bytes);
    let wide: Vec<[f64; 4]> = values.iter().map(|v| v.map(f64::from)).collect();
    let cases = [
        PreviewSettings::default_for(F::Rgba16Float),
        PreviewSettings {
            exposure_ev: 1.0,
            channel: Channel::G,
            range: (-1.0, 2.0),
            srgb_encode: false,
        },
        PreviewSettings {
            exposure_ev: -2.0,
            channel: Channel::A,
            range: (0.0, 1.0),
            srgb_encode: true,
        },
        PreviewSettings {
            exposure_ev: 0.5,
            channel: Channel::B,
            range: (0.25, 4.0),
            srgb_encode: false,
        },
    ];
    assert!(cases[0].srgb_encode && cases[0].range == (0.0, 1.0));
    for s in &cases {
        let got = preview(&gpu, &p, &texture, s);
        assert_eq!(off(&got, &expected(&wide, s)), 0, "{s:?}: {got:?}");
    }
    // Known-bad: the second case's output against the same settings one stop lower.
    let got = preview(&gpu, &p, &texture, &cases[1]);
    let wrong = PreviewSettings {
        exposure_ev: 0.0,
        ..cases[1]
    };
    let missed = off(&got, &expected(&wide, &wrong));
    assert!(
        missed >= 12,
        "one stop of exposure moved only {missed} channels"
    );
    // And with red shown in place of green.
    let wrong = PreviewSettings {
        channel: Channel::R,
        ..cases[1]
    };
    assert!(off(&got, &expected(&wide, &wrong)) >= 12);
}

#[test]
fn one_channel_floats_are_grey_and_unfilterable_floats_are_read() {
    let gpu = support::gpu();
    let p = Preview::new(&gpu.device);
    // R32Float is not filterable without a feature: it takes the unfilterable layout.
    let values = [-1.0f32, 0.3, 7.5, 10.0, 2.5, 1e6];
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    let texture = upload(&gpu, F::R32Float, (3, 2), &bytes);
    let grey: Vec<[f64; 4]> = values
        .iter()
        .map(|&v| [f64::from(v), f64::from(v), f64::from(v), 1.0])
        .collect();
    let s = PreviewSettings {
        range: (0.0, 10.0),
        ..PreviewSettings::default_for(F::R32Float)
    };
    assert!(!s.srgb_encode, "one-channel floats are data, shown linear");
    let got = preview(&gpu, &p, &texture, &s);
    assert_eq!(off(&got, &expected(&grey, &s)), 0, "{got:?}");
    // 0.3 of 10 is 7.65 of 255: the value itself, not a clamp, decides the byte.
    assert_eq!(&got[4..8], &[8, 8, 8, 255]);
    let bad = PreviewSettings {
        range: (0.0, 5.0),
        ..s
    };
    assert!(off(&got, &expected(&grey, &bad)) >= 6);
}

#[test]
fn integer_textures_are_read_as_their_integers() {
    let gpu = support::gpu();
    let p = Preview::new(&gpu.device);
    let counts = [0u16, 1000, 65535, 30000];
    let bytes: Vec<u8> = counts.iter().flat_map(|v| v.to_le_bytes()).collect();
    let texture = upload(&gpu, F::R16Uint, (2, 2), &bytes);
    let s = PreviewSettings::default_for(F::R16Uint);
    assert_eq!(s.range, (0.0, 65535.0));
    let grey: Vec<[f64; 4]> = counts.iter().map(|&v| [f64::from(v); 4]).collect();
    let got = preview(&gpu, &p, &texture, &s);
    assert_eq!(off(&got, &expected(&grey, &s)), 0, "{got:?}");
    assert_eq!(
        got.chunks(4).map(|p| p[0]).collect::<Vec<_>>(),
        [0, 4, 255, 117]
    );

    let signed = [-5i32, 0, 100, -32768, 32767, -1000];
    let bytes: Vec<u8> = signed.iter().flat_map(|v| v.to_le_bytes()).collect();
    let texture = upload(&gpu, F::R32Sint, (3, 2), &bytes);
    let s = PreviewSettings::default_for(F::R32Sint);
    assert_eq!(s.range, (-32768.0, 32767.0));
    let grey: Vec<[f64; 4]> = signed.iter().map(|&v| [f64::from(v); 4]).collect();
    let got = preview(&gpu, &p, &texture, &s);
    assert_eq!(off(&got, &expected(&grey, &s)), 0, "{got:?}");

    let texels = [[10u8, 20, 250, 7], [0, 128, 64, 255]];
    let texture = upload(&gpu, F::Rgba8Uint, (2, 1), texels.as_flattened());
    let s = PreviewSettings {
        channel: Channel::B,
        ..PreviewSettings::default_for(F::Rgba8Uint)
    };
    let wide: Vec<[f64; 4]> = texels.iter().map(|t| t.map(f64::from)).collect();
    let got = preview(&gpu, &p, &texture, &s);
    assert_eq!(off(&got, &expected(&wide, &s)), 0, "{got:?}");
    assert_eq!(&got[..4], &[250, 250, 250, 255]);
    let bad = PreviewSettings {
        channel: Channel::G,
        ..s
    };
    assert!(off(&got, &expected(&wide, &bad)) >= 6);
}

#[test]
fn a_3d_texture_shows_its_first_slice() {
    let gpu = support::gpu();
    let p = Preview::new(&gpu.device);
    // 3x2 texels, 2 slices: slice 0 holds i / 8, slice 1 holds 1 - i / 8.
    let values: Vec<f32> = (0..6)
        .map(|i| i as f32 / 8.0)
        .chain((0..6).map(|i| 1.0 - i as f32 / 8.0))
        .collect();
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("preview test volume"),
        size: wgpu::Extent3d {
            width: 3,
            height: 2,
            depth_or_array_layers: 2,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D3,
        format: F::R32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    gpu.queue.write_texture(
        texture.as_image_copy(),
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(12),
            rows_per_image: Some(2),
        },
        texture.size(),
    );
    let s = PreviewSettings::default_for(F::R32Float);
    let got = preview(&gpu, &p, &texture, &s);
    let grey = |v: &[f32]| -> Vec<[f64; 4]> { v.iter().map(|&x| [f64::from(x); 4]).collect() };
    assert_eq!(off(&got, &expected(&grey(&values[..6]), &s)), 0, "{got:?}");
    // Known-bad: the second slice.
    assert!(off(&got, &expected(&grey(&values[6..]), &s)) >= 12);
}

/// A depth texture cleared to `depth`, for the preview and the readout.
fn cleared_depth(gpu: &Gpu, depth: f32) -> wgpu::Texture {
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("preview test depth"),
        size: wgpu::Extent3d {
            width: 5,
            height: 3,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: F::Depth32Float,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    drop(encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("clear depth"),
        color_attachments: &[],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: &view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(depth),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    }));
    gpu.queue.submit([encoder.finish()]);
    texture
}

#[test]
fn depth_is_read_with_the_depth_sample_type() {
    let gpu = support::gpu();
    let p = Preview::new(&gpu.device);
    let texture = cleared_depth(&gpu, 0.0234375);
    let s = PreviewSettings::default_for(F::Depth32Float);
    assert_eq!((s.range, s.srgb_encode), ((0.0, 1.0), true));
    let got = preview(&gpu, &p, &texture, &s);
    let want = expected(&[[0.0234375, 0.0234375, 0.0234375, 1.0]; 15], &s);
    assert_eq!(off(&got, &want), 0, "{got:?}");
    // Shown linear it would be 6 of 255, nearly black; encoded it is 42.
    assert_eq!(&got[..4], &[42, 42, 42, 255]);
}

#[test]
fn pixel_values_are_the_uploaded_values() {
    let gpu = support::gpu();
    let values: [[f32; 4]; 4] = [
        [0.0, 0.125, 0.25, 1.0],
        [0.5, 2.0, -0.5, 0.75],
        [4.0, 0.0625, 1.5, 0.0],
        [-2.0, 0.03125, 8.0, 0.25],
    ];
    let bytes: Vec<u8> = values
        .iter()
        .flatten()
        .flat_map(|v| half(*v).to_le_bytes())
        .collect();
    let texture = upload(&gpu, F::Rgba16Float, (2, 2), &bytes);
    for (i, v) in values.iter().enumerate() {
        let (x, y) = (i as u32 % 2, i as u32 / 2);
        assert_eq!(
            pixel_value(&gpu, &texture, x, y).unwrap(),
            v.map(f64::from),
            "({x}, {y})"
        );
    }
    assert!(pixel_value(&gpu, &texture, 2, 0).is_err());

    // 32-bit integers come back whole, which an f32 readout could not give.
    let ids = [u32::MAX - 1, 7, 16_777_217, 0];
    let bytes: Vec<u8> = ids.iter().flat_map(|v| v.to_le_bytes()).collect();
    let texture = upload(&gpu, F::R32Uint, (2, 2), &bytes);
    assert_eq!(pixel_value(&gpu, &texture, 0, 1).unwrap()[0], 16_777_217.0);
    assert_eq!(
        pixel_value(&gpu, &texture, 0, 0).unwrap(),
        [
            f64::from(u32::MAX - 1),
            f64::from(u32::MAX - 1),
            f64::from(u32::MAX - 1),
            1.0
        ]
    );

    // sRGB bytes are decoded: 188 is linear 0.5 within the 8-bit step.
    let texture = upload(&gpu, F::Rgba8UnormSrgb, (1, 1), &[188, 0, 255, 51]);
    let v = pixel_value(&gpu, &texture, 0, 0).unwrap();
    assert!(
        (v[0] - 0.5).abs() < 0.003 && v[1] == 0.0 && v[2] == 1.0,
        "{v:?}"
    );
    assert!((v[3] - 0.2).abs() < 1e-6);

    // Depth is copied whole, and the texel picked from it.
    let depth = cleared_depth(&gpu, 0.0234375);
    assert_eq!(
        pixel_value(&gpu, &depth, 4, 2).unwrap(),
        [0.0234375, 0.0234375, 0.0234375, 1.0]
    );
}
