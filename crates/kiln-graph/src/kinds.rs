//! The registry of pass kinds. Each kind has a declarative schema: the attachments and input
//! slots it needs and the type, default and range of each parameter. Validation reads only
//! this, so it needs no GPU; the executor registers an implementation per kind name.

use crate::desc::ParamType;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KindCategory {
    /// Implemented in Rust; draws the scene's meshes or reads its lights.
    Scene,
    /// Defined by a WGSL file and the graph entry alone.
    Generic,
}

/// How many color attachments and whether a depth attachment a kind takes.
#[derive(Clone, Copy, Debug)]
pub struct Attachments {
    pub color_min: u32,
    pub color_max: u32,
    pub depth: DepthNeed,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DepthNeed {
    None,
    Optional,
    /// A depth attachment that is written (`Depth(...)`).
    Write,
    /// Any depth attachment, written or read-only.
    Any,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlotAccess {
    SampledTexture,
    StorageBuffer,
    UniformBuffer,
}

/// A named input of a scene kind: `forward_pbr` reads its AO from the `ao` slot.
#[derive(Clone, Copy, Debug)]
pub struct SlotSchema {
    pub name: &'static str,
    pub access: SlotAccess,
    pub required: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamDefault {
    Bool(bool),
    Number(f64),
    Name(&'static str),
}

#[derive(Clone, Copy, Debug)]
pub struct ParamSchema {
    pub name: &'static str,
    pub ty: ParamType,
    pub default: ParamDefault,
    /// Inclusive range for numbers.
    pub range: Option<(f64, f64)>,
    /// Allowed names for `Enum` parameters.
    pub choices: &'static [&'static str],
    pub doc: &'static str,
}

#[derive(Clone, Copy, Debug)]
pub struct KindSchema {
    pub name: &'static str,
    pub category: KindCategory,
    pub needs_shader: bool,
    pub attachments: Attachments,
    /// Whether the kind records a compute dispatch (no attachments allowed at all).
    pub compute: bool,
    pub slots: &'static [SlotSchema],
    /// `None` for generic kinds: their parameters are whatever the shader declares.
    pub params: Option<&'static [ParamSchema]>,
    pub doc: &'static str,
}

const fn num(
    name: &'static str,
    ty: ParamType,
    default: f64,
    lo: f64,
    hi: f64,
    doc: &'static str,
) -> ParamSchema {
    ParamSchema {
        name,
        ty,
        default: ParamDefault::Number(default),
        range: Some((lo, hi)),
        choices: &[],
        doc,
    }
}

const fn flag(name: &'static str, default: bool, doc: &'static str) -> ParamSchema {
    ParamSchema {
        name,
        ty: ParamType::Bool,
        default: ParamDefault::Bool(default),
        range: None,
        choices: &[],
        doc,
    }
}

const NO_ATTACHMENTS: Attachments = Attachments {
    color_min: 0,
    color_max: 0,
    depth: DepthNeed::None,
};

const fn slot(name: &'static str, access: SlotAccess, required: bool) -> SlotSchema {
    SlotSchema {
        name,
        access,
        required,
    }
}

use ParamType::{F32, U32};
use SlotAccess::{SampledTexture, StorageBuffer};

pub const KINDS: &[KindSchema] = &[
    KindSchema {
        name: "depth_prepass",
        category: KindCategory::Scene,
        needs_shader: false,
        attachments: Attachments {
            color_min: 0,
            color_max: 1,
            depth: DepthNeed::Write,
        },
        compute: false,
        slots: &[],
        // Masked materials are cut at their own cutoff, the one forward shading uses too.
        params: Some(&[]),
        doc: "Draws opaque and masked meshes into depth (and optionally a velocity or normal target).",
    },
    KindSchema {
        name: "skinning",
        category: KindCategory::Scene,
        needs_shader: false,
        attachments: NO_ATTACHMENTS,
        compute: true,
        slots: &[],
        params: Some(&[]),
        doc: "Poses the scene's skinned and morphed meshes into their own vertex buffers when the pose changed; a side-effect pass the mesh-drawing passes run `after`.",
    },
    KindSchema {
        name: "shadow_cascades",
        category: KindCategory::Scene,
        needs_shader: false,
        attachments: Attachments {
            color_min: 0,
            color_max: 0,
            depth: DepthNeed::Write,
        },
        compute: false,
        slots: &[],
        params: Some(&[
            num(
                "cascades",
                U32,
                4.0,
                1.0,
                8.0,
                "number of cascades; equals the depth texture's layers",
            ),
            num(
                "split_lambda",
                F32,
                0.75,
                0.0,
                1.0,
                "blend between uniform (0) and logarithmic (1) splits",
            ),
            num(
                "max_distance",
                F32,
                150.0,
                1.0,
                100_000.0,
                "metres covered by the last cascade",
            ),
            num(
                "normal_bias",
                F32,
                1.5,
                0.0,
                16.0,
                "offset along the normal when sampled, in texels of the first cascade",
            ),
            num(
                "depth_bias",
                F32,
                1.0,
                0.0,
                64.0,
                "constant bias in depth units",
            ),
            num("slope_bias", F32, 2.0, 0.0, 64.0, "slope-scaled bias"),
            num("bias_clamp", F32, 0.01, 0.0, 1.0, "largest bias applied"),
            flag(
                "stabilize",
                true,
                "snap cascades to texels so shadows do not shimmer",
            ),
        ]),
        doc: "Renders the sun's cascaded shadow maps into the layers of one depth array.",
    },
    KindSchema {
        name: "forward_pbr",
        category: KindCategory::Scene,
        needs_shader: false,
        attachments: Attachments {
            color_min: 1,
            color_max: 2,
            depth: DepthNeed::Any,
        },
        compute: false,
        slots: &[
            slot("ao", SampledTexture, false),
            slot("shadows", SampledTexture, false),
            slot("light_grid", StorageBuffer, false),
            slot("environment", SampledTexture, false),
        ],
        params: Some(&[
            num(
                "min_roughness",
                F32,
                0.045,
                0.0,
                1.0,
                "perceptual roughness floor against specular aliasing",
            ),
            num(
                "pcf_radius",
                F32,
                1.5,
                0.0,
                8.0,
                "shadow filter radius in texels",
            ),
            num(
                "exposure_ev",
                F32,
                0.0,
                -16.0,
                16.0,
                "exposure compensation in stops",
            ),
            flag(
                "transparent",
                false,
                "draw blended materials (back to front) instead of opaque ones",
            ),
        ]),
        doc: "Cook-Torrance GGX shading of the scene's opaque or blended meshes.",
    },
    KindSchema {
        name: "gbuffer",
        category: KindCategory::Scene,
        needs_shader: false,
        attachments: Attachments {
            color_min: 1,
            color_max: 8,
            depth: DepthNeed::Any,
        },
        compute: false,
        slots: &[],
        // Masked materials are cut at their own cutoff, the one forward shading uses too.
        params: Some(&[]),
        doc: "Writes material attributes of opaque meshes for deferred lighting.",
    },
    KindSchema {
        name: "deferred_lighting",
        category: KindCategory::Scene,
        needs_shader: false,
        attachments: Attachments {
            color_min: 1,
            color_max: 1,
            depth: DepthNeed::None,
        },
        compute: false,
        slots: &[
            slot("albedo", SampledTexture, true),
            slot("normal", SampledTexture, true),
            slot("material", SampledTexture, true),
            slot("depth", SampledTexture, true),
            slot("ao", SampledTexture, false),
            slot("shadows", SampledTexture, false),
            slot("light_grid", StorageBuffer, false),
            slot("environment", SampledTexture, false),
        ],
        params: Some(&[
            num(
                "min_roughness",
                F32,
                0.045,
                0.0,
                1.0,
                "perceptual roughness floor against specular aliasing",
            ),
            num(
                "pcf_radius",
                F32,
                1.5,
                0.0,
                8.0,
                "shadow filter radius in texels",
            ),
            num(
                "exposure_ev",
                F32,
                0.0,
                -16.0,
                16.0,
                "exposure compensation in stops",
            ),
        ]),
        doc: "Shades the G-buffer with the scene's lights in one fullscreen pass.",
    },
    KindSchema {
        name: "sky",
        category: KindCategory::Scene,
        needs_shader: false,
        attachments: Attachments {
            color_min: 1,
            color_max: 1,
            depth: DepthNeed::Optional,
        },
        compute: false,
        slots: &[slot("environment", SampledTexture, false)],
        params: Some(&[
            num(
                "sun_disk_scale",
                F32,
                1.0,
                0.0,
                20.0,
                "apparent size of the sun disk",
            ),
            num(
                "transmittance_width",
                U32,
                256.0,
                2.0,
                4096.0,
                "texels of the transmittance table along the view angle",
            ),
            num(
                "transmittance_height",
                U32,
                64.0,
                2.0,
                4096.0,
                "texels of the transmittance table along the altitude",
            ),
            num(
                "transmittance_steps",
                U32,
                40.0,
                1.0,
                1024.0,
                "march steps of each transmittance texel",
            ),
            num(
                "multiple_scattering_size",
                U32,
                64.0,
                2.0,
                1024.0,
                "texels of the square multiple-scattering table (sun angle by altitude)",
            ),
            num(
                "multiple_scattering_directions",
                U32,
                8.0,
                1.0,
                64.0,
                "directions per axis over the sphere for each multiple-scattering texel (their square in all)",
            ),
            num(
                "multiple_scattering_steps",
                U32,
                20.0,
                1.0,
                1024.0,
                "march steps along each of those directions",
            ),
            num(
                "sky_view_width",
                U32,
                192.0,
                2.0,
                4096.0,
                "texels of the sky-view table along the azimuth from the sun",
            ),
            num(
                "sky_view_height",
                U32,
                108.0,
                2.0,
                4096.0,
                "texels of the sky-view table along the view zenith angle",
            ),
            num(
                "sky_view_steps",
                U32,
                32.0,
                1.0,
                1024.0,
                "march steps of each sky-view texel",
            ),
            ParamSchema {
                name: "scattering",
                ty: ParamType::Enum,
                default: ParamDefault::Name("all"),
                range: None,
                choices: &["all", "single", "multiple", "ground"],
                doc: "which light the sky shows: all of it, or single scattering, multiple scattering or the sunlit ground alone",
            },
        ]),
        doc: "The scene's atmosphere (Hillaire's transmittance, multiple-scattering and sky-view tables), or its HDR environment, behind everything else.",
    },
    KindSchema {
        name: "compute",
        category: KindCategory::Generic,
        needs_shader: true,
        attachments: NO_ATTACHMENTS,
        compute: true,
        slots: &[],
        params: None,
        doc: "A compute shader dispatch, defined by its WGSL file.",
    },
    KindSchema {
        name: "fullscreen",
        category: KindCategory::Generic,
        needs_shader: true,
        attachments: Attachments {
            color_min: 1,
            color_max: 8,
            depth: DepthNeed::None,
        },
        compute: false,
        slots: &[],
        params: None,
        doc: "A fragment shader over a fullscreen triangle, defined by its WGSL file.",
    },
    KindSchema {
        name: "copy",
        category: KindCategory::Generic,
        needs_shader: false,
        attachments: NO_ATTACHMENTS,
        compute: false,
        slots: &[],
        params: Some(&[]),
        doc: "Copies one texture or buffer into another of the same size and format.",
    },
    KindSchema {
        name: "blit",
        category: KindCategory::Generic,
        needs_shader: false,
        attachments: Attachments {
            color_min: 1,
            color_max: 1,
            depth: DepthNeed::None,
        },
        compute: false,
        slots: &[],
        params: Some(&[flag("linear", true, "filter linearly when sizes differ")]),
        doc: "Draws one sampled texture into a color attachment, scaling and converting format.",
    },
];

pub fn kind(name: &str) -> Option<&'static KindSchema> {
    KINDS.iter().find(|k| k.name == name)
}

pub fn kind_names() -> impl Iterator<Item = &'static str> {
    KINDS.iter().map(|k| k.name)
}
