//! The BRDF: each term against its defining property (normalization, the white furnace,
//! reciprocity) and against values worked by hand, plus the degenerate geometry a shader
//! meets at silhouettes and highlights.

use glam::DVec3;
use kiln_reference::brdf::{
    Dielectric, MIN_PERCEPTUAL_ROUGHNESS, Material, brdf_cos, d_ggx, directional_albedo, f_schlick,
    lambert, specular, v_smith_ggx_correlated,
};
use kiln_reference::quadrature::gauss_legendre_on;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const N: DVec3 = DVec3::Z;

fn dielectric(base: f64, roughness: f64) -> Material {
    Material {
        base_color: [base; 3],
        metallic: 0.0,
        perceptual_roughness: roughness,
        dielectric: Dielectric::GLTF,
    }
}

fn relative(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs().max(f64::MIN_POSITIVE)
}

/// ∫ f(cos θ) dω over the upper hemisphere, for an integrand that depends on θ alone.
/// Substituting θ = atan(eˢ) (so dθ = sin θ cos θ ds and dω = 2π sin²θ cos θ ds) spreads a
/// lobe of any width over a few units of s, where the trapezoid rule on the smooth,
/// exponentially decaying integrand is accurate far beyond the tolerances used here.
fn hemisphere_isotropic(f: impl Fn(f64) -> f64) -> f64 {
    let (lo, hi, steps) = (-40.0f64, 40.0f64, 80_000);
    let step = (hi - lo) / steps as f64;
    let mut sum = 0.0;
    for i in 0..=steps {
        let t = (lo + step * i as f64).exp();
        let cos = 1.0 / (1.0 + t * t).sqrt();
        let sin = t * cos;
        let w = if i == 0 || i == steps { 0.5 } else { 1.0 };
        sum += w * f(cos) * sin * sin * cos;
    }
    TAU * sum * step
}

/// ∫ f(l) dω_l over the upper hemisphere by a product Gauss-Legendre rule in (θ, φ).
fn hemisphere(nodes: usize, f: impl Fn(DVec3) -> f64) -> f64 {
    let thetas = gauss_legendre_on(nodes, 0.0, FRAC_PI_2);
    let phis = gauss_legendre_on(2 * nodes, 0.0, TAU);
    let mut sum = 0.0;
    for &(theta, wt) in &thetas {
        let (sin, cos) = theta.sin_cos();
        for &(phi, wp) in &phis {
            let l = DVec3::new(sin * phi.cos(), sin * phi.sin(), cos);
            sum += wt * wp * f(l) * sin;
        }
    }
    sum
}

fn direction(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

#[test]
fn ndf_integrates_to_one_over_projected_area() {
    // ∫ D(h) (n·h) dω_h = 1, from rough down to the minimum roughness and below.
    let smallest = MIN_PERCEPTUAL_ROUGHNESS * MIN_PERCEPTUAL_ROUGHNESS;
    for alpha in [1.0, 0.5, 0.25, 0.1, 0.05, 0.01, smallest, 1e-4] {
        let total = hemisphere_isotropic(|cos| d_ggx(cos, alpha) * cos);
        assert!(
            (total - 1.0).abs() < 1e-6,
            "alpha {alpha}: ∫ D (n·h) dω = {total}"
        );
    }
}

#[test]
fn ndf_by_hand() {
    for alpha in [1.0, 0.3, 0.01] {
        let a2: f64 = alpha * alpha;
        // Peak: α² / (π (α²)²) = 1 / (π α²); at the horizon: α² / π.
        assert!(relative(d_ggx(1.0, alpha), 1.0 / (PI * a2)) < 1e-14);
        assert!(relative(d_ggx(0.0, alpha), a2 / PI) < 1e-14);
        // cos θ = 0.6: (0.36 (α² - 1) + 1)² in the denominator.
        let f = 0.36 * (a2 - 1.0) + 1.0;
        assert!(relative(d_ggx(0.6, alpha), a2 / (PI * f * f)) < 1e-13);
    }
    // At α = 1 the distribution is uniform in projected area: 1 / π everywhere.
    for cos in [0.0, 0.1, 0.5, 0.99, 1.0] {
        assert!(relative(d_ggx(cos, 1.0), 1.0 / PI) < 1e-15);
    }
}

#[test]
fn visibility_is_heitz_height_correlated_smith() {
    // V = G₂ / (4 NoL NoV) with G₂ = 1 / (1 + Λ(v) + Λ(l)) and, for GGX,
    // Λ(μ) = (-1 + √(1 + α² tan²θ)) / 2 (Heitz 2014): a different route to the same value.
    let lambda = |mu: f64, alpha: f64| {
        let tan2 = (1.0 - mu * mu) / (mu * mu);
        (-1.0 + (1.0 + alpha * alpha * tan2).sqrt()) / 2.0
    };
    for alpha in [1.0, 0.5, 0.1, 0.002] {
        for nov in [1.0, 0.7, 0.2, 0.01] {
            for nol in [1.0, 0.5, 0.05] {
                let g2 = 1.0 / (1.0 + lambda(nov, alpha) + lambda(nol, alpha));
                let want = g2 / (4.0 * nol * nov);
                let got = v_smith_ggx_correlated(nov, nol, alpha);
                assert!(
                    relative(got, want) < 1e-12,
                    "alpha {alpha}, NoV {nov}, NoL {nol}: {got} vs {want}"
                );
            }
        }
    }
    // Head on, nothing is masked: G₂ = 1, V = 1/4.
    assert!(relative(v_smith_ggx_correlated(1.0, 1.0, 0.3), 0.25) < 1e-15);
}

#[test]
fn fresnel_by_hand() {
    let f0 = [0.04, 0.5, 1.0];
    assert_eq!(f_schlick(1.0, f0), f0);
    assert_eq!(f_schlick(0.0, f0), [1.0; 3]);
    // (1 - 0.5)⁵ = 1/32.
    let half = f_schlick(0.5, f0);
    for c in 0..3 {
        assert!((half[c] - (f0[c] + (1.0 - f0[c]) / 32.0)).abs() < 1e-15);
    }
}

#[test]
fn fresnel_equations_by_hand() {
    use kiln_reference::brdf::fresnel_dielectric;
    // Normal incidence: ((η - 1) / (η + 1))², 4% for glass, nothing for η = 1.
    for (eta, want) in [
        (1.5, 0.04),
        (1.0, 0.0),
        (2.0, 1.0 / 9.0),
        (1.33, 0.0200593121),
    ] {
        let got = fresnel_dielectric(1.0, eta);
        assert!((got - want).abs() < 1e-9, "η {eta}: {got} vs {want}");
    }
    // At Brewster's angle, tan θ = η, p-polarized light is not reflected: R = Rs / 2, with
    // Rs = sin²(θ_i - θ_t) / sin²(θ_i + θ_t), the equations' form in angles.
    let eta: f64 = 1.5;
    let theta_i = eta.atan();
    let theta_t = (theta_i.sin() / eta).asin();
    let rs = ((theta_i - theta_t).sin() / (theta_i + theta_t).sin()).powi(2);
    assert!((fresnel_dielectric(theta_i.cos(), eta) - 0.5 * rs).abs() < 1e-12);
    // Grazing light is all reflected; from the denser side, past the critical angle too.
    assert!((fresnel_dielectric(0.0, 1.5) - 1.0).abs() < 1e-12);
    assert_eq!(fresnel_dielectric(0.5, 1.0 / 1.5), 1.0);
}

#[test]
fn dielectric_reflectance_follows_ior_and_specular() {
    let d = |ior, specular, specular_color| Dielectric {
        ior,
        specular,
        specular_color,
    };
    let f0 = d(2.0, 1.0, [1.0; 3]).f0();
    assert!(f0.iter().all(|f| (f - 1.0 / 9.0).abs() < 1e-12), "{f0:?}");
    // ior 0: a reflectance of 1, tinted by the specular color.
    assert_eq!(d(0.0, 1.0, [0.5, 0.25, 1.0]).f0(), [0.5, 0.25, 1.0]);
    // The tinted reflectance is clamped to 1 before the strength scales it.
    let f0 = d(1.5, 0.5, [50.0, 1.0, 0.0]).f0();
    assert!((f0[0] - 0.5).abs() < 1e-15 && (f0[1] - 0.02).abs() < 1e-12 && f0[2] == 0.0);
    assert_eq!(d(1.5, 0.5, [1.0; 3]).f90(), 0.5);
    // Strength 0 leaves no specular reflection on a dielectric, and a metal unchanged.
    let m = |metallic, dielectric| Material {
        base_color: [0.9, 0.5, 0.1],
        metallic,
        perceptual_roughness: 0.5,
        dielectric,
    };
    let (n, v, l) = (
        DVec3::Z,
        DVec3::new(0.3, 0.0, 1.0),
        DVec3::new(-0.2, 0.1, 1.0),
    );
    assert_eq!(
        specular(n, v, l, &m(0.0, d(1.5, 0.0, [1.0; 3])), 0.045),
        [0.0; 3]
    );
    let without = specular(n, v, l, &m(1.0, d(1.5, 0.0, [1.0; 3])), 0.045);
    let plain = specular(n, v, l, &m(1.0, Dielectric::GLTF), 0.045);
    assert!(
        (0..3).all(|c| relative(without[c], plain[c]) < 1e-14),
        "{without:?} vs {plain:?}"
    );
}

#[test]
fn metallic_workflow() {
    let m = |metallic| Material {
        base_color: [0.9, 0.5, 0.1],
        metallic,
        perceptual_roughness: 0.5,
        dielectric: Dielectric::GLTF,
    };
    let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|c| (a[c] - b[c]).abs() < 1e-15);
    assert!(close(m(0.0).f0(), [0.04; 3]), "{:?}", m(0.0).f0());
    assert_eq!(m(0.0).diffuse_albedo(), [0.9, 0.5, 0.1]);
    assert!(close(m(1.0).f0(), [0.9, 0.5, 0.1]), "{:?}", m(1.0).f0());
    assert_eq!((m(0.0).f90(), m(1.0).f90()), (1.0, 1.0));
    assert_eq!(m(1.0).diffuse_albedo(), [0.0; 3]);
    let half = m(0.5).f0();
    assert!((half[0] - 0.47).abs() < 1e-15 && (half[2] - 0.07).abs() < 1e-15);
    // Metallic is clamped to [0, 1], as the shader clamps it.
    assert_eq!(m(1.5).f0(), m(1.0).f0());
    assert_eq!(m(-1.0).diffuse_albedo(), m(0.0).diffuse_albedo());
    // alpha = clamp(roughness, min, 1)².
    assert_eq!(dielectric(0.5, 0.5).alpha(0.045), 0.25);
    assert!((dielectric(0.5, 0.0).alpha(0.045) - 0.045 * 0.045).abs() < 1e-18);
    assert_eq!(dielectric(0.5, 3.0).alpha(0.045), 1.0);
}

#[test]
#[should_panic(expected = "min_roughness")]
fn zero_min_roughness_is_refused() {
    dielectric(0.5, 0.0).alpha(0.0);
}

#[test]
fn brdf_cos_by_hand_head_on() {
    // n = v = l: h = n, NoH = VoH = NoL = NoV = 1. Roughness 0.5, α = 0.25, α² = 1/16:
    // D = 1 / (π α²) = 16/π, V = 1/4, F = F₀ = 0.04; diffuse 0.5/π.
    // (16/π · 1/4 · 0.04 + 0.5/π) · 1 = 0.66/π.
    let got = brdf_cos(N, N, N, &dielectric(0.5, 0.5), 0.045);
    for c in got {
        assert!(relative(c, 0.66 / PI) < 1e-14, "{got:?}");
    }
}

#[test]
fn brdf_cos_by_hand_at_sixty_degrees() {
    // v and l mirrored about n at 60°: h = n, NoV = NoL = VoH = 1/2.
    // D = 16/π; V = 0.5 / (2 · ½ √(¼ · 15/16 + 1/16)) = 0.5 / √0.296875;
    // F = 0.04 + 0.96 / 32 = 0.07; diffuse 0.5/π; all times NoL = ½.
    let s = 60f64.to_radians().sin();
    let v = DVec3::new(s, 0.0, 0.5);
    let l = DVec3::new(-s, 0.0, 0.5);
    let spec = 16.0 / PI * (0.5 / 0.296875f64.sqrt()) * 0.07;
    let want = (spec + 0.5 / PI) * 0.5;
    let got = brdf_cos(N, v, l, &dielectric(0.5, 0.5), 0.045);
    for c in got {
        assert!(relative(c, want) < 1e-13, "{got:?} vs {want}");
    }
}

/// The forward shader's algebra, transcribed literally into f64 (d_ggx, v_smith_ggx_correlated,
/// f_schlick, brdf_cos of `shaders/scene/forward.wgsl`), to show the reference computes the
/// same quantity.
fn shader_brdf_cos(n: DVec3, v: DVec3, l: DVec3, albedo: f64, f0: f64, a: f64) -> f64 {
    let nov = n.dot(v).max(1e-4);
    let h = (v + l) * (v + l).dot(v + l).max(1e-20).sqrt().recip();
    let nol = n.dot(l).clamp(0.0, 1.0);
    let noh = n.dot(h).clamp(0.0, 1.0);
    let voh = v.dot(h).clamp(0.0, 1.0);
    let a2 = a * a;
    let f = (noh * a2 - noh) * noh + 1.0;
    let d = a2 / (PI * f * f);
    let ggx_l = nov * ((nol - nol * a2) * nol + a2).sqrt();
    let ggx_v = nol * ((nov - nov * a2) * nov + a2).sqrt();
    let vis = 0.5 / (ggx_v + ggx_l).max(1e-7);
    let fr = f0 + (1.0 - f0) * (1.0 - voh).powf(5.0);
    (albedo / PI + d * vis * fr) * nol
}

#[test]
fn white_furnace_specular_albedo_is_at_most_one() {
    // With F = 1, a single-scattering microfacet lobe reflects at most what arrives: the
    // masking-shadowing term only removes light.
    let mut worst: f64 = 0.0;
    for r in [0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.85, 1.0] {
        for nov in [0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 1.0] {
            let e = directional_albedo(r, nov, 1 << 16);
            worst = worst.max(e);
            assert!(e <= 1.0 + 1e-4, "roughness {r}, NoV {nov}: E = {e}");
            assert!(e > 0.0, "roughness {r}, NoV {nov}: E = {e}");
        }
    }
    println!("largest specular directional albedo: {worst}");
}

#[test]
fn smooth_surfaces_reflect_nearly_everything_head_on() {
    // Almost nothing is masked at small alpha and normal incidence.
    for r in [0.045, 0.05, 0.1] {
        let e = directional_albedo(r, 1.0, 1 << 16);
        assert!(e > 0.995, "roughness {r}: E = {e}");
    }
    assert!(directional_albedo(0.05, 1.0, 1 << 16) > 0.95);
}

#[test]
fn directional_albedo_at_alpha_one_has_a_closed_form() {
    // At α = 1, D = 1/π and V = 0.5 / (NoL + NoV), so
    // E(μ) = (1/π) 2π ∫₀¹ ½ x / (x + μ) dx = 1 - μ ln(1 + 1/μ).
    for mu in [1.0f64, 0.75, 0.5, 0.25, 0.1, 0.01] {
        let want = 1.0 - mu * (1.0 + 1.0 / mu).ln();
        let got = directional_albedo(1.0, mu, 1 << 18);
        assert!(
            (got - want).abs() < 2e-4,
            "NoV {mu}: sampled {got}, closed form {want}"
        );
    }
}

#[test]
fn directional_albedo_agrees_with_direct_quadrature() {
    // E(μ) = ∫ D V NoL dω_l on a Gauss-Legendre grid over l: no importance sampling, no
    // cancellation of D. Accurate for lobes the grid resolves.
    for (r, nov) in [(0.6, 1.0f64), (0.6, 0.4), (0.8, 0.1), (0.4, 0.7)] {
        let alpha: f64 = r * r;
        let v = DVec3::new((1.0 - nov * nov).sqrt(), 0.0, nov);
        let grid = hemisphere(300, |l| {
            let h = (v + l).normalize();
            d_ggx(h.z, alpha) * v_smith_ggx_correlated(nov, l.z, alpha) * l.z
        });
        let sampled = directional_albedo(r, nov, 1 << 16);
        assert!(
            (sampled - grid).abs() < 5e-4,
            "roughness {r}, NoV {nov}: sampled {sampled}, grid {grid}"
        );
    }
}

#[test]
fn rougher_surfaces_lose_more_energy_head_on() {
    let mut last = f64::INFINITY;
    for r in [0.05, 0.2, 0.4, 0.6, 0.8, 1.0] {
        let e = directional_albedo(r, 1.0, 1 << 16);
        assert!(e < last, "roughness {r}: E = {e} after {last}");
        last = e;
    }
    // And the roughest ends at 1 - ln 2.
    assert!((last - (1.0 - 2f64.ln())).abs() < 2e-4, "{last}");
}

#[test]
fn lambert_with_albedo_one_integrates_to_one() {
    let f = lambert([1.0; 3]);
    assert!(f.iter().all(|&c| relative(c, 1.0 / PI) < 1e-15));
    // Through brdf_cos: two dielectrics that differ only in base color have the same
    // specular lobe (F₀ = 0.04), so their difference is the Lambert term alone, and
    // ∫ (1/π) NoL dω_l = 1.
    let v = direction(0.7, 0.3);
    let (white, black) = (dielectric(1.0, 0.4), dielectric(0.0, 0.4));
    let total = hemisphere(64, |l| {
        brdf_cos(N, v, l, &white, 0.045)[1] - brdf_cos(N, v, l, &black, 0.045)[1]
    });
    assert!((total - 1.0).abs() < 1e-12, "{total}");
}

#[test]
fn degenerate_geometry_stays_finite() {
    let grazing = 1e-9;
    let tilted = DVec3::new(0.6, 0.0, 0.8);
    let cases = [
        ("NoV = 0", DVec3::X, N),
        ("NoL = 0", N, DVec3::X),
        ("NoV = NoL = 0", DVec3::X, DVec3::Y),
        ("v = l = n", N, N),
        ("v = l, tilted", tilted, tilted),
        ("v = -l", tilted, -tilted),
        ("v = -l in the tangent plane", DVec3::X, -DVec3::X),
        (
            "n = h at grazing",
            DVec3::new(1.0, 0.0, grazing),
            DVec3::new(-1.0, 0.0, grazing),
        ),
        ("v below the surface", -N, N),
        ("l below the surface", N, -tilted),
        ("zero vectors", DVec3::ZERO, DVec3::ZERO),
    ];
    let materials = [
        dielectric(1.0, 0.0),
        dielectric(0.5, MIN_PERCEPTUAL_ROUGHNESS),
        dielectric(0.5, 1.0),
        Material {
            base_color: [1.0; 3],
            metallic: 1.0,
            perceptual_roughness: 0.0,
            dielectric: Dielectric::GLTF,
        },
    ];
    for (name, v, l) in cases {
        for m in &materials {
            for min_roughness in [MIN_PERCEPTUAL_ROUGHNESS, 1e-3] {
                let out = brdf_cos(N, v, l, m, min_roughness);
                let spec = specular(N, v, l, m, min_roughness);
                for c in out.into_iter().chain(spec) {
                    assert!(
                        c.is_finite() && c >= 0.0,
                        "{name}, {m:?}, min roughness {min_roughness}: {out:?} / {spec:?}"
                    );
                }
            }
        }
    }
    // At the highlight of the smoothest surface, the value is large but exact:
    // D = 1 / (π α²), V = 1/4, F = 1 for a white metal.
    let a = MIN_PERCEPTUAL_ROUGHNESS * MIN_PERCEPTUAL_ROUGHNESS;
    let peak = specular(N, N, N, &materials[3], MIN_PERCEPTUAL_ROUGHNESS)[0];
    assert!(relative(peak, 0.25 / (PI * a * a)) < 1e-12, "{peak}");
    // NoV is clamped, not zero: the grazing viewer still sees the lobe.
    assert!(brdf_cos(N, DVec3::X, N, &materials[2], 0.045)[0] > 0.0);
}

#[test]
fn light_below_the_horizon_contributes_nothing() {
    let m = dielectric(0.8, 0.3);
    let v = direction(0.4, 0.0);
    for l in [direction(1.7, 0.5), direction(PI, 0.0), -v] {
        assert_eq!(brdf_cos(N, v, l, &m, 0.045), [0.0; 3]);
    }
}

proptest! {
    #[test]
    fn specular_is_reciprocal(
        tv in 0.0f64..1.55, pv in 0.0f64..TAU,
        tl in 0.0f64..1.55, pl in 0.0f64..TAU,
        r in 0.0f64..1.0, metallic in 0.0f64..1.0, base in 0.0f64..1.0,
    ) {
        // Both above the horizon by more than the NoV clamp, which is the one asymmetric
        // step (the shader clamps NoV and NoL differently).
        let (v, l) = (direction(tv, pv), direction(tl, pl));
        let m = Material { base_color: [base, 0.5, 1.0], metallic, perceptual_roughness: r, dielectric: Dielectric::GLTF };
        let there = specular(N, v, l, &m, 0.045);
        let back = specular(N, l, v, &m, 0.045);
        for c in 0..3 {
            prop_assert!(relative(there[c], back[c]) < 1e-12, "{:?} vs {:?}", there, back);
        }
        // The whole BRDF, too: brdf_cos / NoL is symmetric.
        let f_vl = brdf_cos(N, v, l, &m, 0.045)[0] / l.z;
        let f_lv = brdf_cos(N, l, v, &m, 0.045)[0] / v.z;
        prop_assert!(relative(f_vl, f_lv) < 1e-12, "{} vs {}", f_vl, f_lv);
    }

    #[test]
    fn the_reference_computes_the_shaders_quantity(
        tv in 0.0f64..FRAC_PI_2, pv in 0.0f64..TAU,
        tl in 0.0f64..FRAC_PI_2, pl in 0.0f64..TAU,
        r in 0.0f64..1.0, metallic in 0.0f64..1.0, base in 0.0f64..1.0,
    ) {
        let (v, l) = (direction(tv, pv), direction(tl, pl));
        let m = Material { base_color: [base; 3], metallic, perceptual_roughness: r, dielectric: Dielectric::GLTF };
        let got = brdf_cos(N, v, l, &m, 0.045)[0];
        let want = shader_brdf_cos(N, v, l, m.diffuse_albedo()[0], m.f0()[0], m.alpha(0.045));
        prop_assert!(relative(got, want) < 1e-9 || (got - want).abs() < 1e-15, "{} vs {}", got, want);
    }
}
