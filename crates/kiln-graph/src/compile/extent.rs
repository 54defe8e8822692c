//! Resource sizes at a target resolution. Every dimension is checked against the limits
//! profile before any multiplication, and byte sizes are computed in 128 bits, so absurd
//! sizes are errors and never overflow.

use super::resolve::{ResolvedGraph, ResourceId};
use crate::desc::{BufferSize, Mips, ResourceKind, SizeSpec, TextureDesc};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::formats;
use crate::source::Spanned;
use wgpu_types::{Limits, TextureFormat};

/// The largest `Scaled` factor accepted: a render target 64 times the output is a typo.
pub const MAX_SCALE: f64 = 64.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TextureExtent {
    pub format: TextureFormat,
    pub width: u32,
    pub height: u32,
    /// Array layers, or depth for a 3D texture.
    pub depth_or_layers: u32,
    pub is_3d: bool,
    pub mips: u32,
    pub samples: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ResourceSize {
    Texture(TextureExtent),
    Buffer(u64),
}

impl ResourceSize {
    /// Bytes the resource occupies, before heap alignment.
    pub fn bytes(&self) -> u64 {
        match self {
            ResourceSize::Buffer(b) => *b,
            ResourceSize::Texture(t) => t.bytes(),
        }
    }
}

impl TextureExtent {
    pub fn bytes(&self) -> u64 {
        let (bw, bh) = self.format.block_dimensions();
        let texel = u128::from(formats::texel_bytes(self.format));
        let mut total: u128 = 0;
        for level in 0..self.mips {
            let w = u128::from((self.width >> level).max(1)).div_ceil(u128::from(bw));
            let h = u128::from((self.height >> level).max(1)).div_ceil(u128::from(bh));
            let d = if self.is_3d {
                u128::from((self.depth_or_layers >> level).max(1))
            } else {
                u128::from(self.depth_or_layers)
            };
            total += w * h * d * texel;
        }
        u64::try_from(total * u128::from(self.samples)).unwrap_or(u64::MAX)
    }
}

/// The full mip chain length for a size.
pub fn full_mip_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// Sizes of every resource; `None` where the size is invalid (the error is in `diags`).
///
/// A `SameAs` size needs its target's first, so each resource's chain of `SameAs` links is
/// followed to its end and sized back from there, without recursion: a chain may be as
/// long as the file, and names are looked up in a table, not by scanning.
// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn resolve_sizes(
    g: &ResolvedGraph,
    width: u32,
    height: u32,
    limits: &Limits,
    diags: &mut Diagnostics,
) -> Vec<Option<ResourceSize>> {
    let n = g.resource_count();
    let sizes = Sizes {
        g,
        out_w: width,
        out_h: height,
        limits,
    };
    let mut memo: Vec<Option<Option<ResourceSize>>> = vec![None; n];
    let mut on_path = vec![false; n];
    let mut path = Vec::new();
    for start in 0..n {
        if memo[start].is_some() {
            continue;
        }
        path.clear();
        path.push(start);
        on_path[start] = true;
        while let Some(next) = sizes
            .same_as_target(*path.last().expect("not empty"))
            .filter(|&t| memo[t].is_none() && !on_path[t])
        {
            path.push(next);
            on_path[next] = true;
        }
        for &id in path.iter().rev() {
            let size = sizes.size_of(ResourceId(id as u32), &memo, &on_path, diags);
            memo[id] = Some(size);
            on_path[id] = false;
        }
    }
    memo.into_iter().map(|s| s.flatten()).collect()
}

/// What sizing one resource needs to know.
struct Sizes<'a, 'd> {
    g: &'a ResolvedGraph<'d>,
    out_w: u32,
    out_h: u32,
    limits: &'a Limits,
}

impl Sizes<'_, '_> {
    /// The resource a `SameAs` size names, if it is one and the name is known.
    fn same_as_target(&self, id: usize) -> Option<usize> {
        match &self.g.desc.resources[id].kind {
            ResourceKind::Texture(TextureDesc {
                size:
                    Spanned {
                        value: SizeSpec::SameAs { name, .. },
                        ..
                    },
                ..
            }) => self
                .g
                .resource_ids
                .get(name.value.as_str())
                .map(|r| r.index()),
            _ => None,
        }
    }

    /// The size of `id`, whose `SameAs` target (if any) is sized already, or on the path
    /// being sized, which makes a cycle.
    fn size_of(
        &self,
        id: ResourceId,
        memo: &[Option<Option<ResourceSize>>],
        on_path: &[bool],
        diags: &mut Diagnostics,
    ) -> Option<ResourceSize> {
        let (g, out_w, out_h, limits) = (self.g, self.out_w, self.out_h, self.limits);
        let r = &g.desc.resources[id.index()];
        match &r.kind {
            ResourceKind::Buffer(b) => {
                let bytes: Option<u128> = match b.size.value {
                    BufferSize::Bytes(n) => Some(u128::from(n)),
                    BufferSize::PerPixel(n) => {
                        Some(u128::from(out_w) * u128::from(out_h) * u128::from(n))
                    }
                    BufferSize::PerTile {
                        tile,
                        bytes_per_tile,
                    } => {
                        if tile == 0 {
                            diags.push(Diagnostic::error(
                                "range",
                                b.size.span,
                                "tile size must be at least 1",
                            ));
                            None
                        } else {
                            let tiles =
                                u128::from(out_w.div_ceil(tile)) * u128::from(out_h.div_ceil(tile));
                            Some(tiles * u128::from(bytes_per_tile))
                        }
                    }
                };
                bytes.and_then(|bytes| {
                    if bytes == 0 {
                        diags.push(Diagnostic::error(
                            "range",
                            b.size.span,
                            format!("buffer `{}` has size 0", r.name.value),
                        ));
                        None
                    } else if bytes > u128::from(limits.max_buffer_size) {
                        diags.push(
                            Diagnostic::error(
                                "limit",
                                b.size.span,
                                format!(
                                    "buffer `{}` needs {bytes} bytes, over the limit of {}",
                                    r.name.value, limits.max_buffer_size
                                ),
                            )
                            .with_hint("reduce the size or choose a larger `--limits` profile"),
                        );
                        None
                    } else {
                        Some(ResourceSize::Buffer(bytes as u64))
                    }
                })
            }
            ResourceKind::Texture(t) => {
                let base: Option<(u32, u32)> = match &t.size.value {
                    SizeSpec::Output => Some((out_w, out_h)),
                    SizeSpec::Fixed(w, h) => Some((*w, *h)),
                    SizeSpec::Scaled(f) => scaled(*f, out_w, out_h, t.size.span, diags),
                    SizeSpec::SameAs { name, scale } => {
                        match self
                            .g
                            .resource_ids
                            .get(name.value.as_str())
                            .map(|r| r.index())
                        {
                            None => {
                                let names = g.desc.resources.iter().map(|x| x.name.value.as_ref());
                                let mut d = Diagnostic::error(
                                    "unknown-resource",
                                    name.span,
                                    format!("unknown resource `{}`", name.value),
                                );
                                if let Some(h) = crate::diagnostic::did_you_mean(&name.value, names)
                                {
                                    d = d.with_hint(h);
                                }
                                diags.push(d);
                                None
                            }
                            Some(other) if on_path[other] => {
                                diags.push(Diagnostic::error(
                                    "size-cycle",
                                    name.span,
                                    format!("`SameAs` sizes of `{}` form a cycle", r.name.value),
                                ));
                                None
                            }
                            Some(other) => match memo[other].expect("targets are sized first") {
                                Some(ResourceSize::Texture(o)) => {
                                    scaled(*scale, o.width, o.height, t.size.span, diags)
                                }
                                Some(ResourceSize::Buffer(_)) => {
                                    diags.push(Diagnostic::error(
                                        "size",
                                        name.span,
                                        format!(
                                            "`{}` is a buffer; `SameAs` needs a texture",
                                            name.value
                                        ),
                                    ));
                                    None
                                }
                                None => None,
                            },
                        }
                    }
                };
                base.and_then(|(w, h)| texture_extent(g, id, w, h, limits, diags))
            }
        }
    }
}

fn scaled(
    f: f64,
    w: u32,
    h: u32,
    span: crate::source::Span,
    diags: &mut Diagnostics,
) -> Option<(u32, u32)> {
    if !(f > 0.0 && f <= MAX_SCALE) {
        diags.push(Diagnostic::error(
            "range",
            span,
            format!("scale {f} is outside (0, {MAX_SCALE}]"),
        ));
        return None;
    }
    let dim = |x: u32| (f64::from(x) * f).ceil().max(1.0) as u32;
    Some((dim(w), dim(h)))
}

fn texture_extent(
    g: &ResolvedGraph,
    id: ResourceId,
    width: u32,
    height: u32,
    limits: &Limits,
    diags: &mut Diagnostics,
) -> Option<ResourceSize> {
    let r = &g.desc.resources[id.index()];
    let ResourceKind::Texture(t) = &r.kind else {
        return None;
    };
    let name = &r.name.value;
    let is_3d = t.slices.is_some();
    let max_dim = if is_3d {
        limits.max_texture_dimension_3d
    } else {
        limits.max_texture_dimension_2d
    };
    let mut ok = true;
    if width == 0 || height == 0 {
        diags.push(Diagnostic::error(
            "range",
            t.size.span,
            format!("texture `{name}` has a zero dimension ({width}x{height})"),
        ));
        return None;
    }
    if width > max_dim || height > max_dim {
        diags.push(
            Diagnostic::error(
                "limit",
                t.size.span,
                format!(
                    "texture `{name}` is {width}x{height}, over the maximum dimension {max_dim}"
                ),
            )
            .with_hint("reduce the size or choose a larger `--limits` profile"),
        );
        ok = false;
    }
    let layers = t.layers.value;
    if layers == 0 || layers > limits.max_texture_array_layers {
        diags.push(Diagnostic::error(
            "limit",
            t.layers.span,
            format!(
                "texture `{name}` has {layers} layers; allowed are 1 to {}",
                limits.max_texture_array_layers
            ),
        ));
        ok = false;
    }
    let mut depth_or_layers = layers;
    if let Some(slices) = &t.slices {
        if layers != 1 {
            diags.push(Diagnostic::error(
                "size",
                t.layers.span,
                format!("3D texture `{name}` cannot also have layers"),
            ));
            ok = false;
        }
        if slices.value == 0 || slices.value > limits.max_texture_dimension_3d {
            diags.push(Diagnostic::error(
                "limit",
                slices.span,
                format!(
                    "texture `{name}` has {} slices; allowed are 1 to {}",
                    slices.value, limits.max_texture_dimension_3d
                ),
            ));
            ok = false;
        }
        depth_or_layers = slices.value;
    }
    let samples = t.samples.value;
    if !matches!(samples, 1 | 4) {
        diags.push(
            Diagnostic::error(
                "samples",
                t.samples.span,
                format!("sample count {samples} is not supported"),
            )
            .with_hint("portable sample counts are 1 and 4"),
        );
        ok = false;
    }
    let full = full_mip_count(width, height.max(if is_3d { depth_or_layers } else { 1 }));
    let mips = match t.mips.value {
        Mips::Full => full,
        Mips::Count(n) => {
            if n == 0 || n > full {
                diags.push(Diagnostic::error(
                    "range",
                    t.mips.span,
                    format!("texture `{name}` asks for {n} mips; a {width}x{height} texture has 1 to {full}"),
                ));
                ok = false;
            }
            n
        }
    };
    if samples > 1 && (mips > 1 || is_3d || layers > 1) {
        diags.push(Diagnostic::error(
            "samples",
            t.samples.span,
            format!("multisampled texture `{name}` must have one mip and one layer"),
        ));
        ok = false;
    }
    let (bw, bh) = t.format.value.block_dimensions();
    if !width.is_multiple_of(bw) || !height.is_multiple_of(bh) {
        diags.push(Diagnostic::error(
            "size",
            t.size.span,
            format!("texture `{name}` size is not a multiple of its format's block"),
        ));
        ok = false;
    }
    ok.then_some(ResourceSize::Texture(TextureExtent {
        format: t.format.value,
        width,
        height,
        depth_or_layers,
        is_3d,
        mips,
        samples,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mip_chain_lengths() {
        assert_eq!(full_mip_count(1, 1), 1);
        assert_eq!(full_mip_count(1920, 1080), 11);
        assert_eq!(full_mip_count(2048, 2048), 12);
    }

    #[test]
    fn texture_bytes_sum_mips_layers_and_samples() {
        let t = TextureExtent {
            format: TextureFormat::Rgba8Unorm,
            width: 4,
            height: 4,
            depth_or_layers: 2,
            is_3d: false,
            mips: 3,
            samples: 1,
        };
        assert_eq!(t.bytes(), (16 + 4 + 1) * 4 * 2);
        let v = TextureExtent {
            is_3d: true,
            depth_or_layers: 4,
            mips: 2,
            ..t
        };
        assert_eq!(v.bytes(), (4 * 4 * 4 + 2 * 2 * 2) * 4);
    }
}
