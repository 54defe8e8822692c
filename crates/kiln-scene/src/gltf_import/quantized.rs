//! Vertex attributes of any component type, read to f32: glTF's floats and normalized
//! unsigned integers, and the types `KHR_mesh_quantization` adds (positions and texture
//! coordinates as signed or unsigned bytes and shorts, normalized or not; normals and
//! tangents as normalized signed bytes and shorts). The `gltf` crate's readers assume the
//! core types, so a quantized accessor is read here element by element.

use gltf::accessor::{DataType, Dimensions, Item, Iter};
use gltf::mesh::Semantic;

/// The extension's name, as a file lists it in `extensionsUsed` and `extensionsRequired`.
pub const EXTENSION: &str = "KHR_mesh_quantization";

/// Whether an attribute may have this accessor format: glTF 2.0's table (section 3.7.2.1),
/// and with `quantization` the extension's. Anything else would be misread.
pub fn allowed(
    semantic: &Semantic,
    data_type: DataType,
    dimensions: Dimensions,
    normalized: bool,
    quantization: bool,
) -> bool {
    use DataType::*;
    use Dimensions::*;
    let unsigned_normalized = matches!(data_type, U8 | U16) && normalized;
    let any_small_integer = matches!(data_type, I8 | U8 | I16 | U16);
    let signed_normalized = matches!(data_type, I8 | I16) && normalized;
    match semantic {
        Semantic::Positions => {
            dimensions == Vec3 && (data_type == F32 || (quantization && any_small_integer))
        }
        Semantic::Normals => {
            dimensions == Vec3 && (data_type == F32 || (quantization && signed_normalized))
        }
        Semantic::Tangents => {
            dimensions == Vec4 && (data_type == F32 || (quantization && signed_normalized))
        }
        Semantic::TexCoords(_) => {
            dimensions == Vec2
                && (data_type == F32 || unsigned_normalized || (quantization && any_small_integer))
        }
        Semantic::Colors(_) => {
            matches!(dimensions, Vec3 | Vec4) && (data_type == F32 || unsigned_normalized)
        }
        Semantic::Joints(_) => dimensions == Vec4 && matches!(data_type, U8 | U16),
        Semantic::Weights(_) => dimensions == Vec4 && (data_type == F32 || unsigned_normalized),
        Semantic::Extras(_) => true,
    }
}

/// Whether a morph target's offsets may have this format: float VEC3 in glTF 2.0; with
/// `quantization` also signed bytes and shorts, normalized or not for positions, normalized
/// for normals and tangents (the extension's table).
pub fn allowed_offset(
    position: bool,
    data_type: DataType,
    dimensions: Dimensions,
    normalized: bool,
    quantization: bool,
) -> bool {
    let signed = matches!(data_type, DataType::I8 | DataType::I16);
    dimensions == Dimensions::Vec3
        && (data_type == DataType::F32 || (quantization && signed && (position || normalized)))
}

/// An accessor's elements as `N` f32 components each, sparse substitutions applied.
/// Normalized integers map to [0, 1] (unsigned) or [-1, 1] (signed, `max(c / 127, -1)` as
/// glTF 2.0 section 3.11 gives), other integers to their value. `None` when the data lies
/// outside its buffer or the accessor has another number of components.
pub fn read<const N: usize>(
    accessor: &gltf::Accessor,
    buffers: &[gltf::buffer::Data],
) -> Option<Vec<[f32; N]>>
where
    [i8; N]: Item,
    [u8; N]: Item,
    [i16; N]: Item,
    [u16; N]: Item,
    [f32; N]: Item,
{
    if accessor.dimensions().multiplicity() != N {
        return None;
    }
    let normalized = accessor.normalized();
    match accessor.data_type() {
        DataType::I8 => decode::<i8, N>(accessor, buffers, normalized),
        DataType::U8 => decode::<u8, N>(accessor, buffers, normalized),
        DataType::I16 => decode::<i16, N>(accessor, buffers, normalized),
        DataType::U16 => decode::<u16, N>(accessor, buffers, normalized),
        DataType::F32 => decode::<f32, N>(accessor, buffers, false),
        DataType::U32 => None,
    }
}

fn decode<C: Component, const N: usize>(
    accessor: &gltf::Accessor,
    buffers: &[gltf::buffer::Data],
    normalized: bool,
) -> Option<Vec<[f32; N]>>
where
    [C; N]: Item,
{
    let elements = Iter::<[C; N]>::new(accessor.clone(), |b| {
        buffers.get(b.index()).map(|d| d.0.as_slice())
    })?;
    Some(elements.map(|e| e.map(|c| c.to_f32(normalized))).collect())
}

/// One component type's conversion to f32.
trait Component: Copy {
    fn to_f32(self, normalized: bool) -> f32;
}

impl Component for i8 {
    fn to_f32(self, normalized: bool) -> f32 {
        if normalized {
            (f32::from(self) / 127.0).max(-1.0)
        } else {
            f32::from(self)
        }
    }
}

impl Component for u8 {
    fn to_f32(self, normalized: bool) -> f32 {
        if normalized {
            f32::from(self) / 255.0
        } else {
            f32::from(self)
        }
    }
}

impl Component for i16 {
    fn to_f32(self, normalized: bool) -> f32 {
        if normalized {
            (f32::from(self) / 32767.0).max(-1.0)
        } else {
            f32::from(self)
        }
    }
}

impl Component for u16 {
    fn to_f32(self, normalized: bool) -> f32 {
        if normalized {
            f32::from(self) / 65535.0
        } else {
            f32::from(self)
        }
    }
}

impl Component for f32 {
    fn to_f32(self, _: bool) -> f32 {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalized_integers_reach_their_ends_and_signed_ones_clamp_the_extra_negative() {
        assert_eq!(127i8.to_f32(true), 1.0);
        assert_eq!((-127i8).to_f32(true), -1.0);
        assert_eq!((-128i8).to_f32(true), -1.0);
        assert_eq!(255u8.to_f32(true), 1.0);
        assert_eq!(32767i16.to_f32(true), 1.0);
        assert_eq!(i16::MIN.to_f32(true), -1.0);
        assert_eq!(65535u16.to_f32(true), 1.0);
        assert_eq!((-300i16).to_f32(false), -300.0);
        assert_eq!(1000u16.to_f32(false), 1000.0);
    }

    #[test]
    fn quantized_formats_need_the_extension_and_fit_their_attribute() {
        use DataType::*;
        use Dimensions::*;
        let positions = Semantic::Positions;
        assert!(allowed(&positions, F32, Vec3, false, false));
        assert!(!allowed(&positions, I16, Vec3, false, false));
        assert!(allowed(&positions, I16, Vec3, false, true));
        assert!(allowed(&positions, U8, Vec3, true, true));
        assert!(!allowed(&positions, U32, Vec3, false, true));
        // Normals and tangents are only ever normalized signed integers.
        assert!(allowed(&Semantic::Normals, I8, Vec3, true, true));
        assert!(!allowed(&Semantic::Normals, I8, Vec3, false, true));
        assert!(!allowed(&Semantic::Normals, U16, Vec3, true, true));
        assert!(allowed(&Semantic::Tangents, I16, Vec4, true, true));
        assert!(!allowed(&Semantic::Tangents, I16, Vec3, true, true));
        // Texture coordinates: unsigned normalized in core glTF, the rest with the extension.
        let uv = Semantic::TexCoords(0);
        assert!(allowed(&uv, U16, Vec2, true, false));
        assert!(!allowed(&uv, I16, Vec2, false, false));
        assert!(allowed(&uv, I16, Vec2, false, true));
        // Morph target offsets: signed only; normals and tangents normalized.
        assert!(allowed_offset(true, F32, Vec3, false, false));
        assert!(!allowed_offset(true, I16, Vec3, false, false));
        assert!(allowed_offset(true, I16, Vec3, false, true));
        assert!(!allowed_offset(true, U16, Vec3, true, true));
        assert!(allowed_offset(false, I8, Vec3, true, true));
        assert!(!allowed_offset(false, I8, Vec3, false, true));
        assert!(!allowed_offset(false, I8, Vec4, true, true));
    }
}
