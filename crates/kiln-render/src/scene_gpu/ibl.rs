//! Image-based lighting from the scene's equirectangular environment, prepared once when
//! the scene is uploaded:
//! - diffuse: a small irradiance map, the cosine-weighted sum of the whole map for each
//!   normal (`irradiance_map`), which the forward pass reads at the shading normal;
//! - specular: the map prefiltered with the GGX lobe (Karis 2013, the first sum of the split
//!   sum, with n = v = r), one mip level per roughness step (`specular_chain`); the forward
//!   pass reads level `perceptual roughness × (levels - 1)`.
//!
//! Directions follow `shaders/scene/environment.wgsl`: v = 0 is +Y, and u = 0.5 looks down
//! -Z before the map's rotation about +Y.

use glam::Vec3;
use kiln_scene::environment::{EnvironmentMap, PREFILTERED_LEVELS};

/// The largest finite half float: texels above it would become inf in Rgba16Float.
pub const HALF_MAX: f32 = 65504.0;

/// A texel as the GPU stores it: NaN and negative radiance to 0, the rest to `HALF_MAX`.
fn clean(t: &[f32; 3]) -> [f32; 3] {
    t.map(|c| {
        if c.is_nan() {
            0.0
        } else {
            c.clamp(0.0, HALF_MAX)
        }
    })
}

/// The world direction through texel-space coordinates `u, v` in 0..1 of a map rotated by
/// `rotation` radians about +Y; the inverse of the shader's `equirect_uv`.
pub fn equirect_direction(u: f32, v: f32, rotation: f32) -> Vec3 {
    let theta = v * std::f32::consts::PI;
    let angle = (u - 0.5) * std::f32::consts::TAU - rotation;
    let (sin_t, cos_t) = theta.sin_cos();
    Vec3::new(sin_t * angle.sin(), cos_t, -sin_t * angle.cos())
}

/// Width of the irradiance map. Irradiance is smooth, so 64x32 texels, read bilinearly,
/// hold it to a fraction of a percent; the worst place is a pole, where the nearest texel
/// center is 2.8° away.
pub const IRRADIANCE_WIDTH: u32 = 64;

/// Width of the source the irradiance map is summed from: the first box mip at most this
/// wide, so the sum costs 64·32 × 64·32 products at most.
const IRRADIANCE_SOURCE_WIDTH: u32 = 64;

/// Diffuse light as an equirectangular map: each texel holds E(n) / π for the normal n
/// through its center, E(n) = ∫ L(l) max(0, n·l) dl summed over every texel of the source
/// with its exact solid angle. A Lambertian surface of albedo ρ then reflects ρ times the
/// texel. In map space (rotation 0), like the specular chain. `boxes` is `mip_chain` of
/// the map.
pub fn irradiance_map(boxes: &[MipLevel]) -> MipLevel {
    let source = boxes
        .iter()
        .find(|l| l.width <= IRRADIANCE_SOURCE_WIDTH)
        .unwrap_or(&boxes[boxes.len() - 1]);
    let (sw, sh) = (source.width as usize, source.height as usize);
    let d_phi = std::f64::consts::TAU / sw as f64;
    let mut texels = Vec::with_capacity(sw * sh);
    for y in 0..sh {
        let theta0 = std::f64::consts::PI * y as f64 / sh as f64;
        let theta1 = std::f64::consts::PI * (y + 1) as f64 / sh as f64;
        let solid_angle = (d_phi * (theta0.cos() - theta1.cos())) as f32;
        for x in 0..sw {
            let l = equirect_direction(
                (x as f32 + 0.5) / sw as f32,
                (y as f32 + 0.5) / sh as f32,
                0.0,
            );
            let radiance = Vec3::from_array(source.rgb[y * sw + x]) * solid_angle;
            if radiance != Vec3::ZERO {
                texels.push((l, radiance));
            }
        }
    }
    let (w, h) = (
        IRRADIANCE_WIDTH.min(boxes[0].width.max(1)),
        (IRRADIANCE_WIDTH / 2).min(boxes[0].height.max(1)),
    );
    let mut rgb = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let n = equirect_direction(
                (x as f32 + 0.5) / w as f32,
                (y as f32 + 0.5) / h as f32,
                0.0,
            );
            let e = texels.iter().fold(Vec3::ZERO, |e, (l, radiance)| {
                e + *radiance * n.dot(*l).max(0.0)
            });
            rgb.push(
                (e / std::f32::consts::PI)
                    .min(Vec3::splat(HALF_MAX))
                    .to_array(),
            );
        }
    }
    MipLevel {
        width: w,
        height: h,
        rgb,
    }
}

/// One level of the specular mip chain: linear RGB, clamped to the half-float range.
pub struct MipLevel {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[f32; 3]>,
}

/// The map and its box-filtered mips down to 1x1 (odd sizes round down, the last row or
/// column folding into its neighbor).
pub fn mip_chain(map: &EnvironmentMap) -> Vec<MipLevel> {
    let mut levels = vec![MipLevel {
        width: map.width,
        height: map.height,
        rgb: map.rgb.iter().map(clean).collect(),
    }];
    loop {
        let last = levels.last().expect("one level");
        if last.width <= 1 && last.height <= 1 {
            break;
        }
        let (w, h) = ((last.width / 2).max(1), (last.height / 2).max(1));
        let mut rgb = vec![[0.0f32; 3]; (w * h) as usize];
        let mut count = vec![0u32; (w * h) as usize];
        for y in 0..last.height {
            for x in 0..last.width {
                let i = ((y / 2).min(h - 1) * w + (x / 2).min(w - 1)) as usize;
                let t = last.rgb[(y * last.width + x) as usize];
                for c in 0..3 {
                    rgb[i][c] += t[c];
                }
                count[i] += 1;
            }
        }
        for (t, n) in rgb.iter_mut().zip(count) {
            *t = t.map(|c| c / n as f32);
        }
        levels.push(MipLevel {
            width: w,
            height: h,
            rgb,
        });
    }
    levels
}

/// Mip levels of the specular chain: perceptual roughness 0, 0.2, ..., 1. The rough end
/// needs few texels, so the levels halve in size as for ordinary mips.
pub const SPECULAR_LEVELS: usize = 6;

/// The narrowest level 0 of the specular chain: its level 2 (roughness 0.4, a lobe about
/// 20° wide) then still has 5.6° texels.
pub const CHAIN_MIN_WIDTH: u32 = 256;

/// GGX samples per texel of each prefiltered level (index k - 1): the scene's choice
/// (`EnvironmentMap::prefilter_samples`), one count per level below level 0.
pub type PrefilterSamples = [u32; PREFILTERED_LEVELS];

// The scene names one count per level that is prefiltered.
const _: () = assert!(SPECULAR_LEVELS - 1 == PREFILTERED_LEVELS);

fn radical_inverse(mut bits: u32) -> f32 {
    bits = bits.reverse_bits();
    bits as f32 * 2.328_306_4e-10
}

/// Bilinear lookup of direction `dir` in `level`, wrapping in u and clamping in v, as the
/// forward pass's sampler does.
fn bilinear(level: &MipLevel, dir: Vec3) -> Vec3 {
    let angle = dir.x.atan2(-dir.z);
    let u = (angle / std::f32::consts::TAU + 0.5).rem_euclid(1.0);
    let v = dir.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
    let (w, h) = (level.width as i64, level.height as i64);
    let x = u * w as f32 - 0.5;
    let y = (v * h as f32 - 0.5).clamp(0.0, (h - 1) as f32);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let at = |xi: i64, yi: i64| {
        let xi = xi.rem_euclid(w);
        let yi = yi.clamp(0, h - 1);
        Vec3::from_array(level.rgb[(yi * w + xi) as usize])
    };
    let (x0, y0) = (x0 as i64, y0 as i64);
    let top = at(x0, y0).lerp(at(x0 + 1, y0), fx);
    let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), fx);
    top.lerp(bottom, fy)
}

/// Trilinear lookup in the box chain at a fractional level.
fn trilinear(boxes: &[MipLevel], dir: Vec3, lod: f32) -> Vec3 {
    let top = (boxes.len() - 1) as f32;
    let lod = lod.clamp(0.0, top);
    let below = lod.floor() as usize;
    let above = (below + 1).min(boxes.len() - 1);
    bilinear(&boxes[below], dir).lerp(bilinear(&boxes[above], dir), lod - below as f32)
}

/// Radiance around `r` weighted by the GGX lobe of roughness `alpha` (n = v = r).
fn prefilter(boxes: &[MipLevel], r: Vec3, alpha: f32, samples: u32) -> Vec3 {
    let up = if r.y.abs() < 0.999 { Vec3::Y } else { Vec3::X };
    let tx = up.cross(r).normalize();
    let ty = r.cross(tx);
    let a2 = alpha * alpha;
    let texel_solid_angle =
        4.0 * std::f32::consts::PI / (boxes[0].width as f32 * boxes[0].height as f32);
    let mut sum = Vec3::ZERO;
    let mut weight = 0.0;
    for i in 0..samples {
        let (e1, e2) = ((i as f32 + 0.5) / samples as f32, radical_inverse(i));
        // GGX half vector (Walter et al. 2007), around r.
        let cos_t = ((1.0 - e1) / (1.0 + (a2 - 1.0) * e1)).sqrt();
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        let phi = std::f32::consts::TAU * e2;
        let h = tx * (sin_t * phi.cos()) + ty * (sin_t * phi.sin()) + r * cos_t;
        let l = h * (2.0 * r.dot(h)) - r;
        let nol = r.dot(l);
        if nol <= 0.0 {
            continue;
        }
        // With n = v, the density of l is D(h) / 4.
        let f = (cos_t * a2 - cos_t) * cos_t + 1.0;
        let pdf = a2 / (std::f32::consts::PI * f * f) / 4.0;
        let sample_solid_angle = 1.0 / (samples as f32 * pdf.max(1e-8));
        let lod = 0.5 * (sample_solid_angle / texel_solid_angle).log2() + 1.0;
        sum += trilinear(boxes, l, lod) * nol;
        weight += nol;
    }
    if weight > 0.0 {
        sum / weight
    } else {
        trilinear(boxes, r, 0.0)
    }
}

/// The size of level 0 of the specular chain and its number of levels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ChainShape {
    pub width: u32,
    pub height: u32,
    pub levels: usize,
}

/// Level k is 2^k times coarser than the map: below CHAIN_MIN_WIDTH, the rough levels
/// would have texels wider than their lobes, so a small map is enlarged first.
pub fn chain_shape(boxes: &[MipLevel]) -> ChainShape {
    let count = SPECULAR_LEVELS.min(boxes.len());
    let (bw, bh) = (boxes[0].width, boxes[0].height);
    let (w0, h0) = if bw < CHAIN_MIN_WIDTH {
        (CHAIN_MIN_WIDTH, (CHAIN_MIN_WIDTH * bh / bw.max(1)).max(1))
    } else {
        (bw, bh)
    };
    let levels = if (w0, h0) == (bw, bh) {
        count
    } else {
        SPECULAR_LEVELS.min(w0.min(h0).ilog2() as usize + 1)
    };
    ChainShape {
        width: w0,
        height: h0,
        levels,
    }
}

/// The specular chain: level 0 is the map itself, level k the map prefiltered for
/// perceptual roughness k / (levels - 1), each half the size of the one before, read from
/// `boxes`, the map's `mip_chain`, with `samples[k - 1]` GGX samples per texel of level k.
/// Rows are shared between the available threads.
pub fn specular_chain(boxes: &[MipLevel], samples: &PrefilterSamples) -> Vec<MipLevel> {
    let ChainShape {
        width: w0,
        height: h0,
        levels: count,
    } = chain_shape(boxes);
    let (bw, bh) = (boxes[0].width, boxes[0].height);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut levels = Vec::with_capacity(count);
    for k in 0..count {
        let (w, h) = ((w0 >> k).max(1), (h0 >> k).max(1));
        if k == 0 && (w, h) == (bw, bh) {
            levels.push(MipLevel {
                width: w,
                height: h,
                rgb: boxes[0].rgb.clone(),
            });
            continue;
        }
        let perceptual = k as f32 / (count - 1).max(1) as f32;
        let alpha = perceptual * perceptual;
        let mut rgb = vec![[0.0f32; 3]; (w * h) as usize];
        let rows_per_thread = (h as usize).div_ceil(threads).max(1);
        std::thread::scope(|scope| {
            for (chunk, rows) in rgb.chunks_mut(rows_per_thread * w as usize).enumerate() {
                scope.spawn(move || {
                    for (i, texel) in rows.iter_mut().enumerate() {
                        let y = chunk * rows_per_thread + i / w as usize;
                        let x = i % w as usize;
                        // Directions before the map's rotation: the chain is in map space.
                        let r = equirect_direction(
                            (x as f32 + 0.5) / w as f32,
                            (y as f32 + 0.5) / h as f32,
                            0.0,
                        );
                        *texel = if k == 0 {
                            bilinear(&boxes[0], r)
                        } else {
                            prefilter(boxes, r, alpha, samples[k - 1])
                        }
                        .to_array();
                    }
                });
            }
        });
        levels.push(MipLevel {
            width: w,
            height: h,
            rgb,
        });
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;
    use kiln_scene::environment::DEFAULT_PREFILTER_SAMPLES;

    fn map(width: u32, height: u32, f: impl Fn(Vec3) -> [f32; 3]) -> EnvironmentMap {
        let mut rgb = Vec::new();
        for y in 0..height {
            for x in 0..width {
                let u = (x as f32 + 0.5) / width as f32;
                let v = (y as f32 + 0.5) / height as f32;
                rgb.push(f(equirect_direction(u, v, 0.0)));
            }
        }
        EnvironmentMap {
            path: "test.hdr".into(),
            width,
            height,
            rgb,
            intensity: 1.0,
            rotation: 0.0,
            prefilter_samples: DEFAULT_PREFILTER_SAMPLES,
        }
    }

    #[test]
    fn directions_match_the_shader_convention() {
        // u = 0.5 is -Z, v = 0 is +Y, u = 0.75 is +X.
        assert!(equirect_direction(0.5, 0.5, 0.0).abs_diff_eq(Vec3::NEG_Z, 1e-6));
        assert!(equirect_direction(0.3, 0.0, 0.0).abs_diff_eq(Vec3::Y, 1e-6));
        assert!(equirect_direction(0.75, 0.5, 0.0).abs_diff_eq(Vec3::X, 1e-6));
        // The shader adds the rotation to the angle: a texel moves by -rotation.
        let r = std::f32::consts::FRAC_PI_2;
        assert!(equirect_direction(0.75, 0.5, r).abs_diff_eq(Vec3::NEG_Z, 1e-6));
    }

    fn irradiance_at(m: &MipLevel, n: Vec3) -> Vec3 {
        bilinear(m, n) * std::f32::consts::PI
    }

    #[test]
    fn uniform_radiance_gives_pi_times_it_everywhere() {
        let m = map(256, 128, |_| [2.0, 1.0, 0.5]);
        let e = irradiance_map(&mip_chain(&m));
        assert_eq!((e.width, e.height), (64, 32));
        for n in [
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::X,
            Vec3::new(1.0, -2.0, 3.0).normalize(),
        ] {
            let got = irradiance_at(&e, n);
            let want = Vec3::new(2.0, 1.0, 0.5) * std::f32::consts::PI;
            assert!(
                got.abs_diff_eq(want, want.max_element() * 2e-3),
                "{n}: {got}"
            );
        }
    }

    #[test]
    fn a_linear_sky_is_reproduced() {
        // Radiance 1 + y: E(n) = π + (2π/3) n.y.
        let m = map(128, 64, |d| [1.0 + d.y; 3]);
        let e = irradiance_map(&mip_chain(&m));
        for n in [
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::new(0.3, 0.5, -0.8).normalize(),
        ] {
            let want = std::f32::consts::PI + std::f32::consts::TAU / 3.0 * n.y;
            let got = irradiance_at(&e, n).x;
            assert!(
                (got - want).abs() < 0.004 * want.max(1.0),
                "{n}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn a_small_bright_light_lights_what_faces_it() {
        // A light of 10° radius at +X: a normal facing it gets E ≈ L·Ω, the opposite one 0.
        let m = map(256, 128, |d| {
            if d.x > 10f32.to_radians().cos() {
                [100.0; 3]
            } else {
                [0.0; 3]
            }
        });
        let e = irradiance_map(&mip_chain(&m));
        let omega = std::f32::consts::TAU * (1.0 - 10f32.to_radians().cos());
        let facing = irradiance_at(&e, Vec3::X).x;
        assert!(
            (facing - 100.0 * omega).abs() < 0.05 * 100.0 * omega,
            "{facing}"
        );
        assert_eq!(irradiance_at(&e, Vec3::NEG_X).x, 0.0);
    }

    #[test]
    fn mips_halve_to_one_texel_and_keep_the_mean() {
        let m = map(8, 3, |d| [d.x.max(0.0), 1.0, 0.0]);
        let chain = mip_chain(&m);
        let sizes: Vec<(u32, u32)> = chain.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, [(8, 3), (4, 1), (2, 1), (1, 1)]);
        assert!(chain.iter().all(|l| l.rgb.iter().all(|t| t[1] == 1.0)));
    }

    #[test]
    fn texels_beyond_half_range_and_nan_are_clamped() {
        let mut m = map(2, 1, |_| [1.0; 3]);
        m.rgb[0] = [1e9, f32::NAN, -1.0];
        let chain = mip_chain(&m);
        assert_eq!(chain[0].rgb[0], [HALF_MAX, 0.0, 0.0]);
        assert!(
            irradiance_map(&mip_chain(&m))
                .rgb
                .iter()
                .flatten()
                .all(|c| c.is_finite())
        );
    }

    #[test]
    fn prefiltering_keeps_a_uniform_map_uniform_and_spreads_a_spot() {
        let m = map(64, 32, |_| [1.5, 1.0, 0.5]);
        let chain = specular_chain(&mip_chain(&m), &DEFAULT_PREFILTER_SAMPLES);
        assert_eq!(chain.len(), SPECULAR_LEVELS);
        // A 64-wide map is enlarged to 256 first.
        assert_eq!(
            (chain[0].width, chain[1].width, chain[5].width),
            (256, 128, 8)
        );
        for level in &chain {
            for t in &level.rgb {
                assert!(
                    (t[0] - 1.5).abs() < 1e-3 && (t[2] - 0.5).abs() < 1e-3,
                    "{t:?}"
                );
            }
        }
        // A bright spot around +Y: rougher levels hold less of it at its center and more
        // of it away from it.
        let m = map(64, 32, |d| if d.y > 0.98 { [100.0; 3] } else { [0.0; 3] });
        let chain = specular_chain(&mip_chain(&m), &DEFAULT_PREFILTER_SAMPLES);
        let at = |k: usize, d: Vec3| bilinear(&chain[k], d).x;
        let side = Vec3::new(0.5, 0.5, 0.0).normalize();
        assert!(at(1, Vec3::Y) > at(4, Vec3::Y));
        assert!(at(4, side) > at(1, side));
    }
}
