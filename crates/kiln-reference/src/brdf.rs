//! The BRDF of the shading passes (`shaders/scene/lighting.wgsl`, `brdf_cos`), in f64 from the
//! published formulas: a Cook-Torrance specular lobe (Cook and Torrance 1982) with
//!
//! - the GGX / Trowbridge-Reitz normal distribution (Walter et al. 2007, "Microfacet Models
//!   for Refraction through Rough Surfaces"; Trowbridge and Reitz 1975),
//! - Heitz's height-correlated Smith masking-shadowing (Heitz 2014, "Understanding the
//!   Masking-Shadowing Function in Microfacet-Based BRDFs"), folded with the
//!   4·NoL·NoV denominator into a visibility term as Filament writes it (Lagarde and de
//!   Rousiers 2014; Guy and Agopian, "Physically Based Rendering in Filament"),
//! - Schlick's Fresnel approximation (Schlick 1994), between the reflectance at normal
//!   incidence (F0) and at grazing incidence (F90), as glTF's `KHR_materials_specular`
//!   writes it,
//!
//! plus a Lambert diffuse lobe, in the metallic workflow of glTF 2.0 / Burley 2012. The
//! dielectric's F0 comes from its index of refraction through the Fresnel equations
//! ([`fresnel_dielectric`]), not from the shaders' closed form.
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

/// A surface in the metallic workflow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Linear RGB: the diffuse albedo of a dielectric, the specular color of a metal.
    pub base_color: [f64; 3],
    /// 0 dielectric, 1 metal; clamped to [0, 1].
    pub metallic: f64,
    /// Perceptual roughness, whose square is the GGX alpha.
    pub perceptual_roughness: f64,
    /// The specular reflectance of the dielectric part.
    pub dielectric: Dielectric,
}

/// The dielectric part's specular reflectance, with glTF's `KHR_materials_ior` and
/// `KHR_materials_specular`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dielectric {
    /// The index of refraction, seen from air; 0 is glTF's convention for a reflectance of
    /// 1 at normal incidence.
    pub ior: f64,
    /// The specular strength: it scales the reflectance at every angle.
    pub specular: f64,
    /// Tints the reflectance at normal incidence.
    pub specular_color: [f64; 3],
}

impl Dielectric {
    /// glTF's plain dielectric: an index of refraction of 1.5, no change by the specular
    /// extension.
    pub const GLTF: Dielectric = Dielectric {
        ior: 1.5,
        specular: 1.0,
        specular_color: [1.0; 3],
    };

    /// Reflectance at normal incidence: the Fresnel reflectance of the interface, tinted,
    /// clamped to 1 and scaled by the strength (`KHR_materials_specular`).
    pub fn f0(&self) -> [f64; 3] {
        let fresnel = if self.ior == 0.0 {
            1.0
        } else {
            fresnel_dielectric(1.0, self.ior)
        };
        self.specular_color
            .map(|c| (fresnel * c).min(1.0) * self.specular)
    }

    /// Reflectance at grazing incidence: the strength.
    pub fn f90(&self) -> f64 {
        self.specular
    }
}

/// The unpolarized reflectance of a smooth interface from air into a medium of index of
/// refraction `eta`, for light arriving at cos θ = `cos_i`: the mean of the s- and
/// p-polarized reflectances of the Fresnel equations (Born and Wolf, "Principles of
/// Optics", 1.5.2), 1 under total internal reflection.
pub fn fresnel_dielectric(cos_i: f64, eta: f64) -> f64 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    // Snell: sin θ_t = sin θ_i / η.
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    0.5 * (rs * rs + rp * rp)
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

    /// Specular reflectance at normal incidence: the dielectric's (0.04 for glTF's plain
    /// one) for dielectrics, the base color for metals, mixed linearly in between.
    pub fn f0(&self) -> [f64; 3] {
        let m = self.metallic();
        let dielectric = self.dielectric.f0();
        std::array::from_fn(|i| dielectric[i] + (self.base_color[i] - dielectric[i]) * m)
    }

    /// Specular reflectance at grazing incidence: the dielectric's strength, 1 for metals.
    pub fn f90(&self) -> f64 {
        let m = self.metallic();
        self.dielectric.f90() + (1.0 - self.dielectric.f90()) * m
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
    f_schlick_to(voh, f0, 1.0)
}

/// Schlick's approximation towards a grazing reflectance F₉₀ other than 1:
/// F = F₀ + (F₉₀ - F₀)(1 - VoH)⁵ (glTF's `KHR_materials_specular`).
pub fn f_schlick_to(voh: f64, f0: [f64; 3], f90: f64) -> [f64; 3] {
    let f = (1.0 - voh).powi(5);
    f0.map(|f0| f0 + (f90 - f0) * f)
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
    f_schlick_to(c.voh, material.f0(), material.f90()).map(|f| dv * f)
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
