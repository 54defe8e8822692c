//! Irradiance of equirectangular maps: the direction convention against the shader's
//! formula, the exact integral against closed forms and an independent supersampled sum,
//! and the SH9 approximation against the exact value.

use glam::DVec3;
use kiln_reference::irradiance::{
    Equirect, SH9_BAND_FACTORS, equirect_direction, equirect_uv, irradiance, sh9_basis,
    sh9_irradiance, sh9_project,
};
use kiln_reference::quadrature::gauss_legendre_on;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// `count` unit vectors spread evenly over the sphere (a Fibonacci lattice), plus the six
/// axis directions and the normals halfway between them, where conventions go wrong.
fn normals(count: usize) -> Vec<DVec3> {
    let golden = PI * (3.0 - 5f64.sqrt());
    let mut out: Vec<DVec3> = (0..count)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
            let r = (1.0 - y * y).sqrt();
            let phi = golden * i as f64;
            DVec3::new(r * phi.cos(), y, r * phi.sin())
        })
        .collect();
    for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
        out.push(axis);
        out.push(-axis);
    }
    for d in [
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0, -1.0),
        DVec3::new(-1.0, 0.0, 1.0),
        DVec3::new(1.0, -1.0, 1.0),
    ] {
        out.push(d.normalize());
    }
    out
}

fn relative(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs()
}

/// A deterministic map with detail at every scale: smooth gradients, a bright spot and
/// per-texel noise from a hash of the texel index.
fn busy_map(width: usize, height: usize) -> Equirect {
    let mut index = 0u32;
    Equirect::from_fn(width, height, |d| {
        let hash = index.wrapping_mul(2_654_435_761).rotate_left(13) as f32 / u32::MAX as f32;
        index += 1;
        let spot = if d.dot(DVec3::new(0.6, 0.64, -0.48)) > 0.95 {
            20.0
        } else {
            0.0
        };
        [
            1.0 + d.y as f32 + 0.3 * hash + spot,
            0.5 + 0.4 * (d.x * d.z) as f32 + spot,
            2.0 * hash,
        ]
    })
}

/// The map turned about +Y by `columns` texels: texel x moves to x + columns.
fn turned(map: &Equirect, columns: usize) -> Equirect {
    let mut texels = map.texels.clone();
    for y in 0..map.height {
        for x in 0..map.width {
            texels[y * map.width + (x + columns) % map.width] = map.texel(x, y);
        }
    }
    Equirect {
        texels,
        ..map.clone()
    }
}

/// Rotation by `angle` about +Y, in the sense of increasing u: direction(u + angle/2π) =
/// about_y(angle, direction(u)).
fn about_y(angle: f64, d: DVec3) -> DVec3 {
    let (s, c) = angle.sin_cos();
    DVec3::new(d.x * c - d.z * s, d.y, d.x * s + d.z * c)
}

#[test]
fn directions_follow_the_shaders_equirect_uv() {
    // u = fract(atan2(x, -z) / 2π + 0.5), v = acos(y) / π.
    let close = |a: DVec3, b: DVec3| (a - b).length() < 1e-15;
    assert!(close(equirect_direction(0.5, 0.5, 0.0), -DVec3::Z));
    assert!(close(equirect_direction(0.0, 0.5, 0.0), DVec3::Z));
    assert!(close(equirect_direction(0.25, 0.5, 0.0), -DVec3::X));
    assert!(close(equirect_direction(0.75, 0.5, 0.0), DVec3::X));
    assert!(close(equirect_direction(0.3, 0.0, 0.0), DVec3::Y));
    assert!(close(equirect_direction(0.3, 1.0, 0.0), -DVec3::Y));
    // The forward mapping, on the same points: atan2(1, 0) = π/2, so +X is at u = ¾.
    assert_eq!(equirect_uv(DVec3::X, 0.0), [0.75, 0.5]);
    assert_eq!(equirect_uv(-DVec3::Z, 0.0), [0.5, 0.5]);
    assert_eq!(equirect_uv(DVec3::Y, 0.0)[1], 0.0);
    // A rotation adds rotation / 2π to u.
    let [u, _] = equirect_uv(DVec3::X, FRAC_PI_2);
    assert!((u - 0.0).abs() < 1e-15 || (u - 1.0).abs() < 1e-15, "{u}");
}

#[test]
fn equirect_direction_inverts_equirect_uv() {
    for rotation in [0.0, 0.7, -2.0, 10.0] {
        for i in 0..40 {
            for j in 1..20 {
                let (u, v) = ((i as f64 + 0.25) / 40.0, j as f64 / 20.0);
                let d = equirect_direction(u, v, rotation);
                assert!((d.length() - 1.0).abs() < 1e-15);
                let [u2, v2] = equirect_uv(d, rotation);
                assert!(
                    (u2 - u).abs() < 1e-12 && (v2 - v).abs() < 1e-12,
                    "rotation {rotation}: ({u}, {v}) -> {d} -> ({u2}, {v2})"
                );
            }
        }
    }
}

#[test]
fn texel_solid_angles_tile_the_sphere() {
    for (w, h) in [(256, 128), (37, 19), (1, 1), (4, 2)] {
        let map = Equirect {
            width: w,
            height: h,
            texels: vec![[0.0; 3]; w * h],
        };
        let total: f64 = (0..h).map(|y| map.texel_solid_angle(y) * w as f64).sum();
        assert!((total - 4.0 * PI).abs() < 1e-13, "{w}x{h}: {total}");
        for y in 0..h {
            let [t0, t1] = map.row_bounds(y);
            let want = TAU / w as f64 * (t0.cos() - t1.cos());
            assert!((map.texel_solid_angle(y) - want).abs() < 1e-15);
        }
    }
}

#[test]
fn constant_radiance_gives_pi_l_for_every_normal() {
    let l = [1.0f32, 0.5, 2.0];
    for (w, h) in [(256, 128), (37, 19), (5, 3)] {
        let map = Equirect::from_fn(w, h, |_| l);
        let coeffs = sh9_project(&map);
        let mut worst: f64 = 0.0;
        for n in normals(100) {
            let exact = irradiance(&map, n);
            let sh = sh9_irradiance(&coeffs, n);
            for c in 0..3 {
                let want = PI * f64::from(l[c]);
                worst = worst
                    .max(relative(exact[c], want))
                    .max(relative(sh[c], want));
                assert!(
                    relative(exact[c], want) < 1e-12 && relative(sh[c], want) < 1e-12,
                    "{w}x{h}, n {n}: exact {exact:?}, SH {sh:?}, want {want}"
                );
            }
        }
        println!("constant {w}x{h}: worst relative error {worst:.1e}");
    }
}

/// Radiance 1 in the upper hemisphere (texel centers with y > 0), 0 below.
fn upper_hemisphere(w: usize, h: usize) -> Equirect {
    Equirect::from_fn(w, h, |d| if d.y > 0.0 { [1.0; 3] } else { [0.0; 3] })
}

#[test]
fn upper_hemisphere_irradiance_is_the_sky_view_factor() {
    // A plane tilted by β from +Y sees the lit hemisphere over a view factor (1 + cos β)/2,
    // so E(n) = π (1 + n_y) / 2: π facing up, π/2 on edge, 0 facing down. With an even
    // height the horizon is a row boundary, so the map is that step exactly.
    let map = upper_hemisphere(256, 128);
    assert!((irradiance(&map, DVec3::Y)[0] - PI).abs() < 1e-12);
    assert!(irradiance(&map, -DVec3::Y)[0].abs() < 1e-12);
    for n in [DVec3::X, -DVec3::X, DVec3::Z, -DVec3::Z] {
        assert!((irradiance(&map, n)[0] - FRAC_PI_2).abs() < 1e-12, "{n}");
    }
    let mut worst: f64 = 0.0;
    for n in normals(200) {
        let e = irradiance(&map, n)[0];
        let want = PI * (1.0 + n.y) / 2.0;
        worst = worst.max((e - want).abs());
        assert!((e - want).abs() < 1e-11, "n {n}: {e} vs {want}");
    }
    println!("upper hemisphere 256x128: worst absolute error {worst:.1e}");
}

#[test]
fn sh9_is_exact_for_the_upper_hemisphere() {
    // The step's irradiance π(1 + n_y)/2 is linear in n, so nine coefficients hold it
    // exactly: the step's radiance has no l = 2 content (∫₀¹ P₂(x) dx = 0), and the clamped
    // cosine's odd bands above 1 vanish (A₃ = 0), so truncation loses nothing.
    let map = upper_hemisphere(256, 128);
    let coeffs = sh9_project(&map);
    // By hand: L₀₀ = Y₀₀ · 2π, L₁₋₁ = √(3/4π) · ∫_{y>0} y dω = √(3/4π) · π, the rest 0.
    let want = [
        0.5 / PI.sqrt() * TAU,
        (3.0 / (4.0 * PI)).sqrt() * PI,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    for i in 0..9 {
        assert!(
            (coeffs[i][0] - want[i]).abs() < 1e-12,
            "coefficient {i}: {} vs {}",
            coeffs[i][0],
            want[i]
        );
    }
    let mut worst: f64 = 0.0;
    for n in normals(200) {
        let exact = irradiance(&map, n)[0];
        let sh = sh9_irradiance(&coeffs, n)[0];
        if exact > 0.1 * PI {
            worst = worst.max(relative(sh, exact));
        }
    }
    println!("SH9 on the upper hemisphere, 256x128: worst relative error {worst:.1e}");
    assert!(worst < 1e-11, "{worst}");
}

/// Radiance 1 within `half_angle` of `axis` (texel centers), 0 elsewhere: a disk-shaped
/// light such as a sun or a window.
fn cap(w: usize, h: usize, axis: DVec3, half_angle: f64) -> Equirect {
    let cos = half_angle.cos();
    let axis = axis.normalize();
    Equirect::from_fn(w, h, |d| {
        if d.dot(axis) >= cos {
            [1.0; 3]
        } else {
            [0.0; 3]
        }
    })
}

/// The SH9 errors on `map` over normals whose exact irradiance is above a tenth of the
/// largest: the largest relative error, and the largest absolute error over the largest
/// irradiance.
fn sh9_errors(map: &Equirect) -> (f64, f64) {
    let coeffs = sh9_project(map);
    let ns = normals(400);
    let exact: Vec<f64> = ns.iter().map(|&n| irradiance(map, n)[0]).collect();
    let peak = exact.iter().cloned().fold(0.0, f64::max);
    let (mut worst_rel, mut worst_abs): (f64, f64) = (0.0, 0.0);
    for (&n, &e) in ns.iter().zip(&exact) {
        let sh = sh9_irradiance(&coeffs, n)[0];
        worst_abs = worst_abs.max((sh - e).abs() / peak);
        if e > 0.1 * peak {
            worst_rel = worst_rel.max(relative(sh, e));
        }
    }
    (worst_rel, worst_abs)
}

#[test]
fn sh9_error_on_disk_lights_is_bounded() {
    // A disk light is where nine coefficients do worst: its irradiance has a sharp
    // terminator that l ≤ 2 cannot follow. In the limit of a point light the truncated
    // clamped cosine (Ramamoorthi and Hanrahan's A_l) is 1/4 + c/2 + (5/16) P₂(c) for
    // c = cos of the angle to the light: 6.25% high facing it, 0.094 instead of 0 edge-on,
    // and at c = 0.1, where the exact irradiance is a tenth of its peak, 0.1484 instead of
    // 0.1, 48.4% high. So the relative error peaks near the terminator and shrinks as the
    // disk widens. Measured on 512x256 maps over 410 normals:
    //
    //   disk     worst relative error (E > E_max/10)   worst error / E_max
    //   10°      48.35%                                 6.11%
    //   30°      16.77%                                 3.76%
    //   60°       2.34%                                 1.03%
    //
    // The bounds below leave about a tenth of headroom.
    let axis = DVec3::new(0.5, 0.7, -0.3);
    let cases = [
        ("disk of 10°", 10f64.to_radians(), 0.53, 0.067),
        ("disk of 30°", 30f64.to_radians(), 0.185, 0.042),
        ("disk of 60°", 60f64.to_radians(), 0.026, 0.0115),
    ];
    for (name, half_angle, rel_bound, abs_bound) in cases {
        let map = cap(512, 256, axis, half_angle);
        let (rel, abs) = sh9_errors(&map);
        println!(
            "SH9 on a {name}: worst relative error {:.2}% where E > E_max/10; worst error {:.2}% of E_max",
            100.0 * rel,
            100.0 * abs
        );
        assert!(rel < rel_bound, "{name}: relative {rel}");
        assert!(abs < abs_bound, "{name}: absolute {abs}");
        // And it is an approximation: the error is there to measure.
        assert!(abs > 1e-3, "{name}: {abs}");
    }
}

#[test]
fn sh9_of_a_point_light_is_the_truncated_cosine() {
    // Coefficients of a unit delta at d are Y_i(d); by the addition theorem
    // Σ_m Y_lm(d) Y_lm(n) = (2l + 1)/(4π) P_l(d·n), so
    // E(n) = Σ_l A_l (2l + 1)/(4π) P_l(d·n) = 1/4 + (d·n)/2 + (5/16) P₂(d·n).
    let d = DVec3::new(-0.3, 0.4, 0.2).normalize();
    let basis = sh9_basis(d);
    let coeffs: [[f64; 3]; 9] = std::array::from_fn(|i| [basis[i]; 3]);
    for n in normals(50) {
        let x = d.dot(n);
        let want = 0.25 + x / 2.0 + 5.0 / 16.0 * (3.0 * x * x - 1.0) / 2.0;
        let got = sh9_irradiance(&coeffs, n)[0];
        assert!((got - want).abs() < 1e-14, "n {n}: {got} vs {want}");
    }
    // Facing it: 1/4 + 1/2 + 5/16 = 1.0625.
    assert!((sh9_irradiance(&coeffs, d)[0] - 1.0625).abs() < 1e-14);
}

#[test]
fn sh9_basis_is_orthonormal_and_in_the_shaders_order() {
    // Gauss-Legendre in cos θ (10 nodes) times 20 equal steps in φ integrates every
    // polynomial of degree ≤ 4 on the sphere exactly, and products of two basis functions
    // are of degree ≤ 4.
    let mut gram = [[0.0; 9]; 9];
    for (z, wz) in gauss_legendre_on(10, -1.0, 1.0) {
        let r = (1.0 - z * z).sqrt();
        for k in 0..20 {
            let phi = TAU * (k as f64 + 0.5) / 20.0;
            let b = sh9_basis(DVec3::new(r * phi.cos(), r * phi.sin(), z));
            for i in 0..9 {
                for j in 0..9 {
                    gram[i][j] += wz * TAU / 20.0 * b[i] * b[j];
                }
            }
        }
    }
    for (i, row) in gram.iter().enumerate() {
        for (j, &dot) in row.iter().enumerate() {
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((dot - want).abs() < 1e-13, "<Y{i}, Y{j}> = {dot}");
        }
    }
    // The order of forward.wgsl's `irradiance`: 1, y, z, x, xy, yz, 3z² - 1, xz, x² - y²,
    // with the constants of the standard tables.
    let at = |d: DVec3| sh9_basis(d.normalize());
    assert!((at(DVec3::Y)[0] - 0.282095).abs() < 5e-7);
    assert!((at(DVec3::Y)[1] - 0.488603).abs() < 5e-7);
    assert!((at(DVec3::Z)[2] - 0.488603).abs() < 5e-7);
    assert!((at(DVec3::X)[3] - 0.488603).abs() < 5e-7);
    assert!((at(DVec3::new(1.0, 1.0, 0.0))[4] - 1.092548 / 2.0).abs() < 5e-7);
    assert!((at(DVec3::new(0.0, 1.0, 1.0))[5] - 1.092548 / 2.0).abs() < 5e-7);
    assert!((at(DVec3::Z)[6] - 2.0 * 0.315392).abs() < 1e-6);
    assert!((at(DVec3::new(1.0, 0.0, 1.0))[7] - 1.092548 / 2.0).abs() < 5e-7);
    assert!((at(DVec3::X)[8] - 0.546274).abs() < 5e-7);
    assert!((at(DVec3::Y)[8] + 0.546274).abs() < 5e-7);
    assert_eq!(SH9_BAND_FACTORS[0], PI);
    assert_eq!(SH9_BAND_FACTORS[3], TAU / 3.0);
    assert_eq!(SH9_BAND_FACTORS[8], PI / 4.0);
}

#[test]
fn turning_the_map_turns_the_irradiance() {
    // Shifting the columns by k moves every texel's direction by the rotation
    // about_y(2πk/width), so the irradiance at the rotated normal must be the original's.
    // A half turn sends (x, z) to (-x, -z); a quarter turn tells the two senses apart.
    let map = busy_map(64, 32);
    let coeffs = sh9_project(&map);
    for columns in [32, 16, 5] {
        let angle = TAU * columns as f64 / 64.0;
        let rotated = turned(&map, columns);
        let rotated_coeffs = sh9_project(&rotated);
        for n in normals(40) {
            let before = irradiance(&map, n);
            let after = irradiance(&rotated, about_y(angle, n));
            let sh_before = sh9_irradiance(&coeffs, n);
            let sh_after = sh9_irradiance(&rotated_coeffs, about_y(angle, n));
            for c in 0..3 {
                assert!(
                    relative(after[c], before[c]) < 1e-11,
                    "{columns} columns, n {n}: {after:?} vs {before:?}"
                );
                assert!(
                    relative(sh_after[c], sh_before[c]) < 1e-11,
                    "{columns} columns, n {n}: SH {sh_after:?} vs {sh_before:?}"
                );
            }
        }
    }
    // The quarter turn the other way does not match: the test can tell.
    let rotated = turned(&map, 16);
    let n = DVec3::new(0.6, 0.64, -0.48);
    let wrong = irradiance(&rotated, about_y(-FRAC_PI_2, n))[0];
    assert!(relative(wrong, irradiance(&map, n)[0]) > 0.05);
}

#[test]
fn a_single_texel_lights_the_side_the_shader_maps_it_to() {
    // Texel (16, 10) of a 64x32 map is at u ≈ 0.258, which equirect_uv gives to directions
    // near -X: it must light a surface facing -X and leave one facing +X dark.
    let (w, h, tx, ty) = (64, 32, 16, 10);
    let mut texels = vec![[0.0f32; 3]; w * h];
    texels[ty * w + tx] = [1.0; 3];
    let map = Equirect {
        width: w,
        height: h,
        texels,
    };
    let center = map.texel_direction(tx, ty);
    let [u, v] = equirect_uv(center, 0.0);
    assert!((u - 16.5 / 64.0).abs() < 1e-12 && (v - 10.5 / 32.0).abs() < 1e-12);
    assert!(center.x < -0.8, "{center}");
    let omega = map.texel_solid_angle(ty);
    assert!(irradiance(&map, -DVec3::X)[0] > 0.8 * omega);
    assert_eq!(irradiance(&map, DVec3::X)[0], 0.0);
    // Facing the texel: its solid angle, less the cosine falloff across its width.
    let facing = irradiance(&map, center)[0] / omega;
    assert!(facing > 0.998 && facing <= 1.0, "{facing}");
    // Elsewhere, a small light: ΔΩ · max(0, n·center), to the texel's angular size.
    for n in normals(60) {
        let e = irradiance(&map, n)[0];
        let want = omega * n.dot(center).max(0.0);
        assert!((e - want).abs() < 0.06 * omega, "n {n}: {e} vs {want}");
    }
}

/// E(n) by the midpoint rule on k×k sub-texels, with directions from
/// `equirect_direction`: slow and O(1/k²), but independent of the closed-form patch
/// integrals.
fn supersampled_irradiance(map: &Equirect, n: DVec3, k: usize) -> f64 {
    let mut e = 0.0;
    for y in 0..map.height {
        for x in 0..map.width {
            let l = f64::from(map.texel(x, y)[0]);
            for i in 0..k {
                let v0 = (y as f64 + i as f64 / k as f64) / map.height as f64;
                let v1 = (y as f64 + (i + 1) as f64 / k as f64) / map.height as f64;
                let d_omega = TAU / (map.width * k) as f64 * ((PI * v0).cos() - (PI * v1).cos());
                for j in 0..k {
                    let u = (x as f64 + (j as f64 + 0.5) / k as f64) / map.width as f64;
                    let d = equirect_direction(u, (v0 + v1) / 2.0, 0.0);
                    e += l * n.dot(d).max(0.0) * d_omega;
                }
            }
        }
    }
    e
}

#[test]
fn exact_irradiance_matches_a_supersampled_sum() {
    let map = busy_map(24, 12);
    for n in [
        DVec3::new(0.6, 0.64, -0.48),
        DVec3::new(-1.0, 0.2, 0.1).normalize(),
        DVec3::Y,
        DVec3::new(0.0, -0.3, 1.0).normalize(),
    ] {
        let exact = irradiance(&map, n)[0];
        let approx = supersampled_irradiance(&map, n, 48);
        assert!(
            relative(approx, exact) < 1e-4,
            "n {n}: exact {exact}, supersampled {approx}"
        );
    }
}

#[test]
fn sh9_projection_matches_a_supersampled_sum() {
    let map = busy_map(24, 12);
    let coeffs = sh9_project(&map);
    let k = 48;
    let mut approx = [0.0; 9];
    for y in 0..map.height {
        for x in 0..map.width {
            let l = f64::from(map.texel(x, y)[0]);
            for i in 0..k {
                let v0 = (y as f64 + i as f64 / k as f64) / map.height as f64;
                let v1 = (y as f64 + (i + 1) as f64 / k as f64) / map.height as f64;
                let d_omega = TAU / (map.width * k) as f64 * ((PI * v0).cos() - (PI * v1).cos());
                for j in 0..k {
                    let u = (x as f64 + (j as f64 + 0.5) / k as f64) / map.width as f64;
                    let b = sh9_basis(equirect_direction(u, (v0 + v1) / 2.0, 0.0));
                    for (a, b) in approx.iter_mut().zip(b) {
                        *a += l * b * d_omega;
                    }
                }
            }
        }
    }
    for i in 0..9 {
        assert!(
            (coeffs[i][0] - approx[i]).abs() < 1e-4 * coeffs[0][0],
            "coefficient {i}: exact {}, supersampled {}",
            coeffs[i][0],
            approx[i]
        );
    }
}

#[test]
#[should_panic(expected = "texels")]
fn a_map_short_of_texels_is_refused() {
    let map = Equirect {
        width: 4,
        height: 2,
        texels: vec![[1.0; 3]; 7],
    };
    irradiance(&map, DVec3::Y);
}
