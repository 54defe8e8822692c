//! glTF meshes to scene meshes: triangles only, every attribute read to f32.

use super::{GltfFile, quantized};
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
    let quantization = file
        .document
        .extensions_used()
        .any(|e| e == quantized::EXTENSION);
    for (semantic, accessor) in primitive.attributes() {
        check_format(&semantic, &accessor, quantization)
            .map_err(|m| invalid(file, format!("{what}: {m}")))?;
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
    // Positions, normals, tangents and texture coordinates may be quantized.
    let accessor = |s: Semantic| primitive.get(&s);
    let positions: Vec<Vec3> = accessor(Semantic::Positions)
        .and_then(|a| quantized::read::<3>(&a, &file.buffers))
        .ok_or_else(|| missing("POSITION"))?
        .into_iter()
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
    let normals = match accessor(Semantic::Normals) {
        Some(a) => Some(
            quantized::read::<3>(&a, &file.buffers)
                .ok_or_else(|| missing("NORMAL"))?
                .into_iter()
                .map(Vec3::from)
                .collect(),
        ),
        None => None,
    };
    let tangents = match accessor(Semantic::Tangents) {
        Some(a) => Some(
            quantized::read::<4>(&a, &file.buffers)
                .ok_or_else(|| missing("TANGENT"))?
                .into_iter()
                .map(Vec4::from)
                .collect(),
        ),
        None => None,
    };
    let uv = |set: u32| match accessor(Semantic::TexCoords(set)) {
        Some(a) => quantized::read::<2>(&a, &file.buffers)
            .map(|t| Some(t.into_iter().map(Vec2::from).collect()))
            .ok_or_else(|| missing(&format!("TEXCOORD_{set}"))),
        None => Ok(None),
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
    let morph_targets = read_morph_targets(file, primitive, quantization, what)?;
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

/// The primitive's morph targets: float offsets, or with KHR_mesh_quantization the
/// (normalized) signed bytes and shorts it allows; counted against the vertices later,
/// with the other attributes.
fn read_morph_targets(
    file: &GltfFile,
    primitive: &gltf::Primitive,
    quantization: bool,
    what: &str,
) -> Result<Vec<MorphTarget>, SceneError> {
    let count = primitive.morph_targets().len();
    if count > MAX_MORPH_TARGETS {
        return Err(invalid(
            file,
            format!("{what}: {count} morph targets; at most {MAX_MORPH_TARGETS} are supported"),
        ));
    }
    let mut out = Vec::with_capacity(count);
    for (t, target) in primitive.morph_targets().enumerate() {
        let mut offsets = [None, None, None];
        for (k, (name, accessor)) in [
            ("POSITION", target.positions()),
            ("NORMAL", target.normals()),
            ("TANGENT", target.tangents()),
        ]
        .into_iter()
        .enumerate()
        {
            let Some(a) = accessor else { continue };
            let (t_, d, normalized) = (a.data_type(), a.dimensions(), a.normalized());
            if !quantized::allowed_offset(k == 0, t_, d, normalized, quantization) {
                let hint = if !quantization
                    && quantized::allowed_offset(k == 0, t_, d, normalized, true)
                {
                    format!(" (allowed only with {})", quantized::EXTENSION)
                } else {
                    String::new()
                };
                return Err(invalid(
                    file,
                    format!(
                        "{what}: morph target {t}'s {name} offsets are {t_:?} {d:?}{}, \
                         which glTF does not allow{hint}",
                        if normalized { " (normalized)" } else { "" }
                    ),
                ));
            }
            let values = quantized::read::<3>(&a, &file.buffers).ok_or_else(|| {
                SceneError::new(
                    file.path,
                    SceneErrorKind::OutOfRange(format!(
                        "{what}: morph target {t}'s {name} data lies outside its buffer"
                    )),
                )
            })?;
            offsets[k] = Some(values.into_iter().map(Vec3::from).collect());
        }
        let [p, n, g] = offsets;
        out.push(MorphTarget::new(p, n, g));
    }
    Ok(out)
}

/// Refuses an accessor format the attribute may not have: the readers would misread it.
fn check_format(
    semantic: &Semantic,
    accessor: &gltf::Accessor,
    quantization: bool,
) -> Result<(), String> {
    let (t, d, normalized) = (
        accessor.data_type(),
        accessor.dimensions(),
        accessor.normalized(),
    );
    if quantized::allowed(semantic, t, d, normalized, quantization) {
        return Ok(());
    }
    let hint = if !quantization && quantized::allowed(semantic, t, d, normalized, true) {
        format!(" unless the file uses {}", quantized::EXTENSION)
    } else {
        String::new()
    };
    Err(format!(
        "attribute {} has an accessor of {t:?} {d:?}{}, which glTF does not allow{hint}",
        semantic.to_string(),
        if normalized { " (normalized)" } else { "" }
    ))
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
