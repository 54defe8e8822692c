//! glTF meshes to scene meshes: triangles only, every attribute read to f32.

use super::GltfFile;
use crate::error::{SceneError, SceneErrorKind};
use crate::material::Material;
use crate::mesh::deform::{MAX_MORPH_TARGETS, MorphTarget};
use crate::mesh::topology::{Topology, to_triangle_list};
use crate::mesh::{Mesh, VertexData};
use crate::scene::Scene;
use glam::{Vec2, Vec3, Vec4};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::{Mode, Semantic};

/// Adds every mesh of the file. Returns the scene mesh index of each glTF mesh, or `None`
/// for a mesh that had no triangles to keep.
pub fn import(
    file: &GltfFile,
    materials: &[usize],
    scene: &mut Scene,
) -> Result<Vec<Option<usize>>, SceneError> {
    let mut default_material = None;
    let mut out = Vec::new();
    for mesh in file.document.meshes() {
        let name = mesh
            .name()
            .map_or_else(|| format!("mesh {}", mesh.index()), str::to_string);
        let mut primitives = Vec::new();
        for primitive in mesh.primitives() {
            let what = match mesh.name() {
                Some(n) => format!(
                    "mesh {} (`{n}`) primitive {}",
                    mesh.index(),
                    primitive.index()
                ),
                None => format!("mesh {} primitive {}", mesh.index(), primitive.index()),
            };
            let topology = match primitive.mode() {
                Mode::Triangles => Topology::TriangleList,
                Mode::TriangleStrip => Topology::TriangleStrip,
                Mode::TriangleFan => Topology::TriangleFan,
                skipped => {
                    scene.warn(
                        file.path,
                        format!(
                            "{what}: {} primitives are not drawn; skipped",
                            mode_name(skipped)
                        ),
                    );
                    continue;
                }
            };
            if primitive.get(&Semantic::Joints(1)).is_some() {
                scene.warn(
                    file.path,
                    format!(
                        "{what}: JOINTS_1 / WEIGHTS_1 are ignored; four joint influences are used"
                    ),
                );
            }
            let data = read_vertex_data(file, &primitive, topology, &what)?;
            let material = match primitive.material().index() {
                Some(i) => materials[i],
                None => *default_material.get_or_insert_with(|| {
                    scene.materials.push(Material::gltf_default());
                    scene.materials.len() - 1
                }),
            };
            let primitive = data
                .into_primitive(material, &what)
                .map_err(|kind| SceneError::new(file.path, kind))?;
            primitives.push(primitive);
        }
        let targets: Vec<usize> = primitives.iter().map(|p| p.morph_targets.len()).collect();
        if targets.windows(2).any(|w| w[0] != w[1]) {
            return Err(invalid(
                file,
                format!(
                    "mesh {}: its primitives have different numbers of morph targets ({targets:?})",
                    mesh.index()
                ),
            ));
        }
        if let (Some(weights), Some(&n)) = (mesh.weights(), targets.first())
            && weights.len() != n
        {
            return Err(invalid(
                file,
                format!(
                    "mesh {}: {} default weights for {n} morph targets",
                    mesh.index(),
                    weights.len()
                ),
            ));
        }
        if primitives.is_empty() {
            out.push(None);
        } else {
            scene.meshes.push(Mesh { name, primitives });
            out.push(Some(scene.meshes.len() - 1));
        }
    }
    Ok(out)
}

fn read_vertex_data(
    file: &GltfFile,
    primitive: &gltf::Primitive,
    topology: Topology,
    what: &str,
) -> Result<VertexData, SceneError> {
    for (semantic, accessor) in primitive.attributes() {
        check_format(&semantic, &accessor).map_err(|m| invalid(file, format!("{what}: {m}")))?;
    }
    if let Some(indices) = primitive.indices()
        && !matches!(
            (indices.data_type(), indices.dimensions()),
            (
                DataType::U8 | DataType::U16 | DataType::U32,
                Dimensions::Scalar
            )
        )
    {
        return Err(invalid(
            file,
            format!("{what}: indices must be unsigned integer scalars"),
        ));
    }
    let reader = primitive.reader(|b| file.buffers.get(b.index()).map(|d| d.0.as_slice()));
    let missing = |attribute: &str| {
        SceneError::new(
            file.path,
            SceneErrorKind::OutOfRange(format!(
                "{what}: the {attribute} data lies outside its buffer"
            )),
        )
    };
    let present = |s: Semantic| primitive.get(&s).is_some();
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or_else(|| missing("POSITION"))?
        .map(Vec3::from)
        .collect();
    let raw_indices: Vec<u32> = match primitive.indices() {
        Some(_) => reader
            .read_indices()
            .ok_or_else(|| missing("index"))?
            .into_u32()
            .collect(),
        None => (0..positions.len() as u32).collect(),
    };
    let normals = match present(Semantic::Normals) {
        true => Some(
            reader
                .read_normals()
                .ok_or_else(|| missing("NORMAL"))?
                .map(Vec3::from)
                .collect(),
        ),
        false => None,
    };
    let tangents = match present(Semantic::Tangents) {
        true => Some(
            reader
                .read_tangents()
                .ok_or_else(|| missing("TANGENT"))?
                .map(Vec4::from)
                .collect(),
        ),
        false => None,
    };
    let uv = |set: u32| match present(Semantic::TexCoords(set)) {
        true => reader
            .read_tex_coords(set)
            .map(|t| Some(t.into_f32().map(Vec2::from).collect()))
            .ok_or_else(|| missing(&format!("TEXCOORD_{set}"))),
        false => Ok(None),
    };
    let (uv0, uv1) = (uv(0)?, uv(1)?);
    let colors = match present(Semantic::Colors(0)) {
        true => Some(
            reader
                .read_colors(0)
                .ok_or_else(|| missing("COLOR_0"))?
                .into_rgba_f32()
                .map(Vec4::from)
                .collect(),
        ),
        false => None,
    };
    let (joints, weights) = match (present(Semantic::Joints(0)), present(Semantic::Weights(0))) {
        (false, false) => (None, None),
        (true, true) => (
            Some(
                reader
                    .read_joints(0)
                    .ok_or_else(|| missing("JOINTS_0"))?
                    .into_u16()
                    .collect(),
            ),
            Some(
                reader
                    .read_weights(0)
                    .ok_or_else(|| missing("WEIGHTS_0"))?
                    .into_f32()
                    .map(Vec4::from)
                    .collect(),
            ),
        ),
        _ => {
            return Err(invalid(
                file,
                format!("{what}: JOINTS_0 and WEIGHTS_0 must come together"),
            ));
        }
    };
    let morph_targets = read_morph_targets(file, primitive, &reader, what)?;
    Ok(VertexData {
        positions,
        normals,
        tangents,
        uv0,
        uv1,
        colors,
        joints,
        weights,
        morph_targets,
        indices: to_triangle_list(topology, &raw_indices),
    })
}

/// The primitive's morph targets: float offsets (KHR_mesh_quantization's integer ones are
/// refused), counted against the vertices later, with the other attributes.
fn read_morph_targets<'a, 's, F>(
    file: &GltfFile,
    primitive: &gltf::Primitive,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    what: &str,
) -> Result<Vec<MorphTarget>, SceneError>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    let count = primitive.morph_targets().len();
    if count > MAX_MORPH_TARGETS {
        return Err(invalid(
            file,
            format!("{what}: {count} morph targets; at most {MAX_MORPH_TARGETS} are supported"),
        ));
    }
    for (t, target) in primitive.morph_targets().enumerate() {
        for (name, accessor) in [
            ("POSITION", target.positions()),
            ("NORMAL", target.normals()),
            ("TANGENT", target.tangents()),
        ] {
            if let Some(a) = accessor
                && (a.data_type(), a.dimensions()) != (DataType::F32, Dimensions::Vec3)
            {
                return Err(invalid(
                    file,
                    format!(
                        "{what}: morph target {t}'s {name} offsets are {:?} {:?}, not float VEC3",
                        a.data_type(),
                        a.dimensions()
                    ),
                ));
            }
        }
    }
    let read = |v: Option<gltf::accessor::Iter<'s, [f32; 3]>>| -> Option<Vec<Vec3>> {
        v.map(|i| i.map(Vec3::from).collect())
    };
    let mut out = Vec::with_capacity(count);
    for (t, ((p, n, g), target)) in reader
        .read_morph_targets()
        .zip(primitive.morph_targets())
        .enumerate()
    {
        let (p, n, g) = (read(p), read(n), read(g));
        for (name, accessor, data) in [
            ("POSITION", target.positions(), p.is_some()),
            ("NORMAL", target.normals(), n.is_some()),
            ("TANGENT", target.tangents(), g.is_some()),
        ] {
            if accessor.is_some() && !data {
                return Err(SceneError::new(
                    file.path,
                    SceneErrorKind::OutOfRange(format!(
                        "{what}: morph target {t}'s {name} data lies outside its buffer"
                    )),
                ));
            }
        }
        out.push(MorphTarget::new(p, n, g));
    }
    Ok(out)
}

/// The accessor formats glTF 2.0 allows for each attribute (without KHR_mesh_quantization).
/// The `gltf` readers assume them and panic on others.
fn check_format(semantic: &Semantic, accessor: &gltf::Accessor) -> Result<(), String> {
    use DataType::*;
    use Dimensions::*;
    let (t, d, normalized) = (
        accessor.data_type(),
        accessor.dimensions(),
        accessor.normalized(),
    );
    let ok = match semantic {
        Semantic::Positions | Semantic::Normals => (t, d) == (F32, Vec3),
        Semantic::Tangents => (t, d) == (F32, Vec4),
        Semantic::TexCoords(_) => d == Vec2 && (t == F32 || (matches!(t, U8 | U16) && normalized)),
        Semantic::Colors(_) => {
            matches!(d, Vec3 | Vec4) && (t == F32 || (matches!(t, U8 | U16) && normalized))
        }
        Semantic::Joints(_) => d == Vec4 && matches!(t, U8 | U16),
        Semantic::Weights(_) => d == Vec4 && (t == F32 || (matches!(t, U8 | U16) && normalized)),
        Semantic::Extras(_) => true,
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "attribute {} has an accessor of {t:?} {d:?}{}, which glTF does not allow",
            semantic.to_string(),
            if normalized { " (normalized)" } else { "" }
        ))
    }
}

fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Points => "POINTS",
        Mode::Lines => "LINES",
        Mode::LineLoop => "LINE_LOOP",
        Mode::LineStrip => "LINE_STRIP",
        Mode::Triangles => "TRIANGLES",
        Mode::TriangleStrip => "TRIANGLE_STRIP",
        Mode::TriangleFan => "TRIANGLE_FAN",
    }
}

fn invalid(file: &GltfFile, message: String) -> SceneError {
    SceneError::new(file.path, SceneErrorKind::Gltf(message))
}
