//! The samplers every generic pass can use. They are fixed objects, the same for every pass,
//! so they live in one bind group (`@group(2)`) with a fixed binding per name, and a shader
//! declares the ones it uses (or imports them from `common/samplers.wgsl`).

use serde::{Deserialize, Serialize};

/// The bind group of the shared samplers.
pub const SAMPLER_GROUP: u32 = 2;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Filter {
    Linear,
    Nearest,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AddressMode {
    ClampToEdge,
    Repeat,
}

/// One shared sampler: what the executor creates for its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct NamedSampler {
    pub name: &'static str,
    pub binding: u32,
    /// Min, mag and mipmap filter.
    pub filter: Filter,
    pub address: AddressMode,
    /// A comparison sampler (`sampler_comparison`) with `LessEqual`, for shadow maps that
    /// store standard depth (cleared to 1.0).
    pub comparison: bool,
}

impl NamedSampler {
    /// Whether WebGPU counts it as filtering, which unfilterable textures must not meet.
    pub fn filtering(&self) -> bool {
        self.filter == Filter::Linear && !self.comparison
    }
}

pub const SAMPLERS: &[NamedSampler] = &[
    NamedSampler {
        name: "linear_clamp",
        binding: 0,
        filter: Filter::Linear,
        address: AddressMode::ClampToEdge,
        comparison: false,
    },
    NamedSampler {
        name: "point_clamp",
        binding: 1,
        filter: Filter::Nearest,
        address: AddressMode::ClampToEdge,
        comparison: false,
    },
    NamedSampler {
        name: "linear_repeat",
        binding: 2,
        filter: Filter::Linear,
        address: AddressMode::Repeat,
        comparison: false,
    },
    NamedSampler {
        name: "point_repeat",
        binding: 3,
        filter: Filter::Nearest,
        address: AddressMode::Repeat,
        comparison: false,
    },
    NamedSampler {
        name: "shadow_compare",
        binding: 4,
        filter: Filter::Linear,
        address: AddressMode::ClampToEdge,
        comparison: true,
    },
];

pub fn named_sampler(name: &str) -> Option<&'static NamedSampler> {
    SAMPLERS.iter().find(|s| s.name == name)
}
