//! The BRDF of the shading passes (`shaders/scene/lighting.wgsl`, `brdf_cos`), in f64 from the
//! published formulas: a Cook-Torrance specular lobe (Cook and Torrance 1982) with
//!
//! - the GGX / Trowbridge-Reitz normal distribution (Walter et al. 2007, "Microfacet Models
//!   for Refraction through Rough Surfaces"; Trowbridge and Reitz 1975),
//! - Heitz's height-correlated Smith masking-shadowing (Heitz 2014, "Understanding the
//!   Masking-Shadowing Function in Microfacet-Based BRDFs"), folded with the
//!   4·NoL·NoV denominator into a visibility term as Filament writes it (Lagarde and de
//!   Rousiers 2014; Guy and Agopian, "Physically Based Rendering in Filament"),
//! - Schlick's Fresnel approximation (Schlick 1994),
//!
//! plus a Lambert diffuse lobe, in the metallic workflow of glTF 2.0 / Burley 2012.
//!
//! Filament's clamps carry over: perceptual roughness at least a `min_roughness`, NoV at
//! least 1e-4, NoL, NoH and VoH clamped to [0, 1].

mod albedo;

pub use albedo::directional_albedo;

use glam::DVec3;
use std::f64::consts::PI;

/// Filament's lowest perceptual roughness, and the forward pass's default `min_roughness`:
/// below it, the specular highlight of a light is smaller than a pixel and aliases.
pub const MIN_PERCEPTUAL_ROUGHNESS: f64 = 0.045;

/// The least NoV: at exactly 0 the visibility term divides by zero.
pub const MIN_NOV: f64 = 1e-4;

/// Reflectance at normal incidence of the dielectrics the metallic workflow assumes (an
/// index of refraction of 1.5).
pub const DIELECTRIC_F0: f64 = 0.04;

/// A surface in the metallic workflow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Linear RGB: the diffuse albedo of a dielectric, the specular color of a metal.
    pub base_color: [f64; 3],
    /// 0 dielectric, 1 metal; clamped to [0, 1].
    pub metallic: f64,
    /// Perceptual roughness, whose square is the GGX alpha.
    pub perceptual_roughness: f64,
}

impl Material {
    /// The GGX alpha: perceptual roughness clamped to [`min_roughness`, 1], squared
    /// (Burley 2012). `min_roughness` must be in (0, 1]: at alpha 0 the NDF is a Dirac delta
    /// and has no value to compare with.
    pub fn alpha(&self, min_roughness: f64) -> f64 {
        assert!(
            min_roughness > 0.0 && min_roughness <= 1.0,
            "min_roughness must be in (0, 1], not {min_roughness}"
        );
        let r = self.perceptual_roughness.max(min_roughness).min(1.0);
        r * r
    }

    fn metallic(&self) -> f64 {
        self.metallic.clamp(0.0, 1.0)
    }

    /// Specular reflectance at normal incidence: 0.04 for dielectrics, the base color for
    /// metals, mixed linearly in between.
    pub fn f0(&self) -> [f64; 3] {
        let m = self.metallic();
        self.base_color
            .map(|c| DIELECTRIC_F0 + (c - DIELECTRIC_F0) * m)
    }

    /// The Lambert lobe's albedo: metals have no diffuse reflection.
    pub fn diffuse_albedo(&self) -> [f64; 3] {
        let m = self.metallic();
        self.base_color.map(|c| c * (1.0 - m))
    }
}

/// The GGX normal distribution D(h) for cos θ_h = `noh` and roughness `alpha` (> 0):
/// α² / (π ((n·h)²(α² - 1) + 1)²) (Walter et al. 2007, eq. 33). Normalized so that
/// ∫ D(h) (n·h) dω_h = 1 over the hemisphere.
pub fn d_ggx(noh: f64, alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    // (n·h)²(α² - 1) + 1 written as sin²θ_h + (n·h)² α²: near the peak, n·h → 1, the
    // original form cancels 1 - (n·h)² against α², which is tiny for smooth surfaces;
    // (1 - x)(1 + x) keeps 1 - x exact there (Sterbenz).
    let sin2 = (1.0 - noh) * (1.0 + noh);
    let f = sin2 + noh * noh * a2;
    a2 / (PI * f * f)
}

/// The height-correlated Smith visibility V = G₂ / (4 NoL NoV) for roughness `alpha`:
/// 0.5 / (NoL √(NoV²(1 - α²) + α²) + NoV √(NoL²(1 - α²) + α²)) (Heitz 2014, in
/// Filament's form). The denominator is at least NoV·α, positive under the clamps. (The
/// shader also floors it at 1e-7, which at the default minimum roughness never acts:
/// 1e-4 · 0.045² > 2e-7.)
pub fn v_smith_ggx_correlated(nov: f64, nol: f64, alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    let ggx_v = nol * (nov * nov * (1.0 - a2) + a2).sqrt();
    let ggx_l = nov * (nol * nol * (1.0 - a2) + a2).sqrt();
    0.5 / (ggx_v + ggx_l)
}

/// Schlick's Fresnel approximation F = F₀ + (1 - F₀)(1 - VoH)⁵ (Schlick 1994).
pub fn f_schlick(voh: f64, f0: [f64; 3]) -> [f64; 3] {
    let f = (1.0 - voh).powi(5);
    f0.map(|f0| f0 + (1.0 - f0) * f)
}

/// The Lambert BRDF, albedo / π: a perfectly diffuse surface of that albedo.
pub fn lambert(albedo: [f64; 3]) -> [f64; 3] {
    albedo.map(|a| a / PI)
}

/// The cosines the BRDF needs, clamped as the forward pass clamps them.
struct Cosines {
    nov: f64,
    nol: f64,
    noh: f64,
    voh: f64,
}

fn cosines(n: DVec3, v: DVec3, l: DVec3) -> Cosines {
    let (n, v, l) = (
        n.normalize_or_zero(),
        v.normalize_or_zero(),
        l.normalize_or_zero(),
    );
    // v = -l has no half vector; the shader's safe_normalize makes it 0, so NoH = VoH = 0.
    // Then n·l = -n·v: either the light is below the surface (NoL = 0, no contribution) or
    // the viewer is (NoV clamped to 1e-4); either way the result is finite.
    let h = (v + l).normalize_or_zero();
    Cosines {
        nov: n.dot(v).max(MIN_NOV),
        nol: n.dot(l).clamp(0.0, 1.0),
        noh: n.dot(h).clamp(0.0, 1.0),
        voh: v.dot(h).clamp(0.0, 1.0),
    }
}

/// The specular BRDF D·V·F (per sr) at normal `n`, towards the viewer `v` and the light `l`
/// (all unit vectors, pointing away from the surface).
pub fn specular(n: DVec3, v: DVec3, l: DVec3, material: &Material, min_roughness: f64) -> [f64; 3] {
    let c = cosines(n, v, l);
    let a = material.alpha(min_roughness);
    let dv = d_ggx(c.noh, a) * v_smith_ggx_correlated(c.nov, c.nol, a);
    f_schlick(c.voh, material.f0()).map(|f| dv * f)
}

/// BRDF × cos θ_l for one light direction: (Lambert + D·V·F) · NoL, the
/// radiance-independent part of a light's contribution, as the forward pass's `brdf_cos`
/// computes it. Vectors as for [`specular`].
pub fn brdf_cos(n: DVec3, v: DVec3, l: DVec3, material: &Material, min_roughness: f64) -> [f64; 3] {
    let nol = cosines(n, v, l).nol;
    let spec = specular(n, v, l, material, min_roughness);
    let diffuse = lambert(material.diffuse_albedo());
    std::array::from_fn(|i| (diffuse[i] + spec[i]) * nol)
}
