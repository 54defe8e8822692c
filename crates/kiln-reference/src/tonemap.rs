//! The display tone curves of `shaders/common/tonemapping.wgsl` and the color helpers of
//! `shaders/common/color.wgsl` that surround them, in f64. The tonemap pass
//! (`shaders/tonemap.wgsl`) computes, per pixel,
//! `srgb_encode(tonemap(operator, sanitize_hdr(hdr * exposure_scale(ev))))`, the last step
//! done by the sRGB render target.
//!
//! The curves take scene-linear Rec. 709 color, finite and non-negative (what
//! [`sanitize_hdr`] returns), and give display-linear color in [0, 1].

mod aces;
mod agx;
mod color;
mod pbr_neutral;
mod srgb;

pub use aces::aces_fitted;
pub use agx::agx;
pub use color::{HALF_MAX, exposure_scale, sanitize_hdr};
pub use pbr_neutral::pbr_neutral;
pub use srgb::srgb_encode;

/// A display tone curve, as the `operator` parameter of the tonemap pass selects it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Operator {
    /// Stephen Hill's fit of ACES ([`aces_fitted`]).
    Aces,
    /// Troy Sobotka's AgX base curve ([`agx`]).
    Agx,
    /// Khronos PBR Neutral ([`pbr_neutral`]).
    PbrNeutral,
}

impl Operator {
    /// The operator of index `index`: 0 ACES, 1 AgX, 2 PBR Neutral. Any other index is ACES,
    /// the `default` case of the shader's `apply`.
    pub fn from_index(index: u32) -> Operator {
        match index {
            1 => Operator::Agx,
            2 => Operator::PbrNeutral,
            _ => Operator::Aces,
        }
    }

    /// The index the shader knows this operator by.
    pub fn index(self) -> u32 {
        match self {
            Operator::Aces => 0,
            Operator::Agx => 1,
            Operator::PbrNeutral => 2,
        }
    }
}

/// Display-linear color in [0, 1] for scene-linear `rgb` (finite, non-negative).
pub fn tonemap(operator: Operator, rgb: [f64; 3]) -> [f64; 3] {
    match operator {
        Operator::Aces => aces_fitted(rgb),
        Operator::Agx => agx(rgb),
        Operator::PbrNeutral => pbr_neutral(rgb),
    }
}
