//! Every glTF model in ../shared/assets/gltf, loaded and checked.

mod support;

use glam::{Vec2, Vec3, Vec4};
use kiln_scene::{
    AlphaMode, ColorSpace, LightKind, Projection, Scene, SceneSummary, TangentSource, UvTransform,
    Wrap, load,
};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use support::{is_unit, model};

/// What each model must give: distinct meshes, primitives, point lights, cameras, animation
/// clips, and the warnings (each listed text must appear in exactly one warning, and there
/// are no others).
struct Expected {
    meshes: usize,
    primitives: usize,
    point_lights: usize,
    cameras: usize,
    clips: usize,
    warnings: &'static [&'static str],
}

const fn plain(meshes: usize, primitives: usize) -> Expected {
    Expected {
        meshes,
        primitives,
        point_lights: 0,
        cameras: 0,
        clips: 0,
        warnings: &[],
    }
}

fn expectations() -> HashMap<&'static str, Expected> {
    HashMap::from([
        (
            "AlphaBlendModeTest/glTF-Binary/AlphaBlendModeTest.glb",
            plain(9, 9),
        ),
        ("Box/glTF-Binary/Box.glb", plain(1, 1)),
        (
            "BoxAnimated/glTF-Binary/BoxAnimated.glb",
            Expected {
                clips: 1,
                ..plain(2, 2)
            },
        ),
        ("Box/glTF-Embedded/Box.gltf", plain(1, 1)),
        (
            "Cameras/glTF/Cameras.gltf",
            Expected {
                cameras: 2,
                ..plain(1, 1)
            },
        ),
        ("DamagedHelmet/glTF-Binary/DamagedHelmet.glb", plain(1, 1)),
        ("FlightHelmet/glTF/FlightHelmet.gltf", plain(6, 6)),
        (
            // Its glass is transmissive (KHR_materials_transmission, with a texture).
            "LightsPunctualLamp/glTF/LightsPunctualLamp.gltf",
            Expected {
                point_lights: 5,
                ..plain(3, 3)
            },
        ),
        (
            // The four point and line meshes are skipped, the strip and the fan converted.
            "MeshPrimitiveModes/glTF/MeshPrimitiveModes.gltf",
            Expected {
                warnings: &[
                    "POINTS primitives are not drawn",
                    "LINES primitives are not drawn",
                    "LINE_LOOP primitives are not drawn",
                    "LINE_STRIP primitives are not drawn",
                ],
                ..plain(3, 3)
            },
        ),
        (
            "MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb",
            plain(102, 123),
        ),
        (
            "MultiUVTest/glTF-Binary/MultiUVTest.glb",
            Expected {
                cameras: 1,
                ..plain(1, 1)
            },
        ),
        (
            "NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb",
            plain(1, 1),
        ),
        (
            "OrientationTest/glTF-Binary/OrientationTest.glb",
            plain(13, 13),
        ),
        (
            // A skin of two joints; the animation turns the upper one.
            "SimpleSkin/glTF/SimpleSkin.gltf",
            Expected {
                clips: 1,
                ..plain(1, 1)
            },
        ),
        (
            // Two morph targets, their weights animated.
            "SimpleMorph/glTF/SimpleMorph.gltf",
            Expected {
                clips: 1,
                ..plain(1, 1)
            },
        ),
        (
            "TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb",
            plain(5, 5),
        ),
        (
            "TextureSettingsTest/glTF-Binary/TextureSettingsTest.glb",
            plain(10, 10),
        ),
        (
            "TextureTransformTest/glTF/TextureTransformTest.gltf",
            plain(9, 9),
        ),
        (
            "VertexColorTest/glTF-Binary/VertexColorTest.glb",
            plain(2, 2),
        ),
        ("WaterBottle/glTF/WaterBottle.gltf", plain(1, 1)),
    ])
}

fn find_models(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            find_models(&path, out);
        } else if path.extension().is_some_and(|e| e == "gltf" || e == "glb") {
            out.push(path);
        }
    }
}

/// Every model, loaded once for all tests of this file (in parallel: the big textures take
/// most of the time).
fn models() -> &'static HashMap<String, Scene> {
    static MODELS: OnceLock<HashMap<String, Scene>> = OnceLock::new();
    MODELS.get_or_init(|| {
        let root = support::assets().join("gltf");
        let mut files = Vec::new();
        find_models(&root, &mut files);
        files.sort();
        std::thread::scope(|s| {
            let handles: Vec<_> = files
                .iter()
                .map(|f| {
                    let key = f
                        .strip_prefix(&root)
                        .unwrap()
                        .to_string_lossy()
                        .replace('\\', "/");
                    s.spawn(move || (key, load(f)))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    let (key, result) = h.join().unwrap();
                    let scene = result.unwrap_or_else(|e| panic!("{key} must load: {e}"));
                    (key, scene)
                })
                .collect()
        })
    })
}

fn scene(key: &str) -> &'static Scene {
    models()
        .get(key)
        .unwrap_or_else(|| panic!("{key} was not found under ../shared/assets/gltf"))
}

#[test]
fn every_model_loads_with_exactly_the_expected_warnings() {
    let expected = expectations();
    let models = models();
    let mut keys: Vec<&String> = models.keys().collect();
    keys.sort();
    assert_eq!(
        keys.len(),
        expected.len(),
        "every model needs an expectation, and every expectation a model: {keys:?}"
    );
    for key in keys {
        let s = &models[key];
        let e = expected
            .get(key.as_str())
            .unwrap_or_else(|| panic!("no expectation for {key}: decide what it must give"));
        let summary = SceneSummary::of(s);
        assert_eq!(summary.meshes, e.meshes, "{key} meshes");
        assert_eq!(summary.primitives, e.primitives, "{key} primitives");
        assert_eq!(summary.lights.point, e.point_lights, "{key} point lights");
        assert_eq!(s.cameras.len(), e.cameras, "{key} cameras");
        assert_eq!(s.animations.len(), e.clips, "{key} animation clips");
        assert_eq!(
            s.warnings.len(),
            e.warnings.len(),
            "{key} warnings: {:#?}",
            s.warnings
        );
        for text in e.warnings {
            let matching = s
                .warnings
                .iter()
                .filter(|w| w.message.contains(text))
                .count();
            assert_eq!(matching, 1, "{key}: `{text}` in {:#?}", s.warnings);
        }
        assert!(
            s.warnings.iter().all(|w| w.file.ends_with(key)),
            "{key}: warnings name the file"
        );
        check_mesh_data(key, s);
        check_textures(key, s);
        assert!(summary.bounds.is_some(), "{key} draws something");
    }
}

/// Data every renderer relies on: matching lengths, indices in range, unit normals, unit
/// tangents with a sign, and for generated tangents orthogonality to the normal.
fn check_mesh_data(key: &str, s: &Scene) {
    for mesh in &s.meshes {
        for p in &mesh.primitives {
            let n = p.vertex_count();
            assert!(n > 0 && p.indices.len() % 3 == 0, "{key}/{}", mesh.name);
            assert!(p.indices.iter().all(|&i| (i as usize) < n));
            assert_eq!(p.normals.len(), n);
            assert_eq!(p.tangents.len(), n);
            for opt in [&p.uv0, &p.uv1] {
                assert!(opt.as_ref().is_none_or(|v| v.len() == n));
            }
            assert!(p.colors.as_ref().is_none_or(|v| v.len() == n));
            assert!(p.material < s.materials.len());
            assert!(
                p.normals.iter().all(|v| is_unit(*v, 1e-3)),
                "{key}/{}",
                mesh.name
            );
            if p.tangent_source == TangentSource::Generated {
                for (t, n) in p.tangents.iter().zip(&p.normals) {
                    assert!(is_unit(t.truncate(), 1e-4), "{key}/{}: {t}", mesh.name);
                    assert!(t.truncate().dot(*n).abs() < 1e-4, "{key}/{}", mesh.name);
                    assert!(t.w == 1.0 || t.w == -1.0);
                }
            }
            assert!(p.bounds.min.is_finite() && p.bounds.max.is_finite());
        }
    }
}

fn check_textures(key: &str, s: &Scene) {
    for t in &s.textures {
        assert!(t.width > 0 && t.height > 0, "{key}: {t:?}");
        assert_eq!(
            t.rgba8.len(),
            (t.width * t.height * 4) as usize,
            "{key}: {t:?}"
        );
    }
    for m in &s.materials {
        for slot in m.textures() {
            assert!(slot.texture < s.textures.len());
        }
        // Color textures are sRGB, data textures linear.
        for (slot, space) in [
            (&m.base_color_texture, ColorSpace::Srgb),
            (&m.emissive_texture, ColorSpace::Srgb),
            (&m.normal_texture, ColorSpace::Linear),
            (&m.metallic_roughness_texture, ColorSpace::Linear),
            (&m.occlusion_texture, ColorSpace::Linear),
        ] {
            if let Some(slot) = slot {
                assert_eq!(
                    s.textures[slot.texture].color_space, space,
                    "{key}: {}",
                    m.name
                );
            }
        }
    }
}

#[test]
fn box_bounds_and_both_encodings_agree() {
    let glb = scene("Box/glTF-Binary/Box.glb");
    let bounds = glb.world_bounds().unwrap();
    assert!(
        (bounds.min - Vec3::splat(-0.5)).abs().max_element() < 1e-6,
        "{bounds:?}"
    );
    assert!(
        (bounds.max - Vec3::splat(0.5)).abs().max_element() < 1e-6,
        "{bounds:?}"
    );
    assert_eq!(
        glb.meshes[0].bounds().unwrap(),
        bounds,
        "the root's rotation keeps the cube"
    );
    let embedded = scene("Box/glTF-Embedded/Box.gltf");
    let (a, b) = (
        &glb.meshes[0].primitives[0],
        &embedded.meshes[0].primitives[0],
    );
    assert_eq!(
        a.positions, b.positions,
        "data: URI buffers read the same bytes"
    );
    assert_eq!(a.indices, b.indices);
    assert_eq!(SceneSummary::of(glb).triangles, 12);
    // The root node's matrix rotates -90 degrees about x; the child holds the mesh.
    let child = &glb.entities[1];
    assert_eq!(child.parent, Some(0));
    let up = child.world.transform_vector3(Vec3::Y);
    assert!((up - Vec3::NEG_Z).length() < 1e-6, "{up}");
}

#[test]
fn strips_and_fans_become_front_facing_triangle_lists() {
    let s = scene("MeshPrimitiveModes/glTF/MeshPrimitiveModes.gltf");
    let triangles = |name: &str| {
        let mesh = s.meshes.iter().find(|m| m.name == name).unwrap();
        let p = &mesh.primitives[0];
        // The hexagon faces +z: each converted triangle must keep that winding.
        for t in p.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| p.positions[t[k] as usize]);
            assert!((b - a).cross(c - a).z > 0.0, "{name}: {t:?}");
        }
        assert!(p.normals.iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
        p.triangle_count()
    };
    assert_eq!(triangles("mesh with TRIANGLES"), 6);
    assert_eq!(triangles("mesh with GL_TRIANGLE_STRIP"), 4);
    assert_eq!(triangles("mesh with GL_TRIANGLE_FAN"), 6);
    // All seven nodes stay in the hierarchy; the skipped ones draw nothing.
    assert_eq!(s.entities.len(), 7);
    assert_eq!(s.mesh_instances(), 3);
}

#[test]
fn lamp_has_five_placed_point_lights() {
    let s = scene("LightsPunctualLamp/glTF/LightsPunctualLamp.gltf");
    assert_eq!(s.lights.len(), 5);
    assert!(
        s.lights
            .iter()
            .all(|l| matches!(l.kind, LightKind::Point { range: None }))
    );
    let first = s.lights.iter().find(|l| l.name == "Point").unwrap();
    assert_eq!(first.intensity, 15.0);
    assert!((first.color - Vec3::new(1.0, 0.631_875, 0.239_099_76)).length() < 1e-6);
    let white = s.lights.iter().find(|l| l.name == "Point.002").unwrap();
    assert_eq!(
        (white.color, white.intensity),
        (Vec3::ONE, 1.5),
        "color defaults to white"
    );
    for l in &s.lights {
        let node = &s.entities[l.entity];
        assert_eq!(
            node.light,
            Some(s.lights.iter().position(|x| x.name == l.name).unwrap())
        );
        assert_eq!(l.position, node.world.w_axis.truncate(), "{}", l.name);
        assert!(is_unit(l.direction, 1e-5));
    }
    // The bulb light sits inside the lamp's bounds.
    let bounds = s.world_bounds().unwrap();
    assert!(
        s.lights.iter().any(|l| {
            (bounds.min.cmple(l.position)).all() && (l.position.cmple(bounds.max)).all()
        })
    );
}

#[test]
fn cameras_model_has_a_perspective_and_an_orthographic_camera() {
    let s = scene("Cameras/glTF/Cameras.gltf");
    let [perspective, orthographic] = &s.cameras[..] else {
        panic!("two cameras");
    };
    assert_eq!(
        perspective.projection,
        Projection::Perspective {
            fov_y: 0.7,
            aspect_ratio: Some(1.0),
            near: 0.01,
            far: Some(100.0),
            reversed_z: true
        }
    );
    assert_eq!(
        orthographic.projection,
        Projection::Orthographic {
            xmag: 1.0,
            ymag: 1.0,
            near: 0.01,
            far: 100.0,
            reversed_z: true
        }
    );
    for c in &s.cameras {
        assert_eq!(c.position(), Vec3::new(0.5, 0.5, 3.0));
        assert_eq!(c.forward(), Vec3::NEG_Z);
        // The file's far plane maps to depth 0 under reversed-Z.
        let clip = c.projection.matrix(1.0) * Vec4::new(0.0, 0.0, -100.0, 1.0);
        assert!((clip.z / clip.w).abs() < 1e-5);
    }
}

#[test]
fn supplied_tangents_are_kept_unchanged() {
    let path = model("NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb");
    let gltf = gltf::Gltf::open(&path).unwrap();
    let buffers = gltf::import_buffers(&gltf.document, path.parent(), gltf.blob.clone()).unwrap();
    let raw = gltf
        .document
        .meshes()
        .next()
        .unwrap()
        .primitives()
        .next()
        .unwrap();
    let file_tangents: Vec<Vec4> = raw
        .reader(|b| Some(&buffers[b.index()].0))
        .read_tangents()
        .unwrap()
        .map(Vec4::from)
        .collect();
    let p = &scene("NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb").meshes[0]
        .primitives[0];
    assert_eq!(p.tangent_source, TangentSource::Supplied);
    assert_eq!(p.tangents, file_tangents);
    // The mirrored half of the model has the other handedness.
    assert!(p.tangents.iter().any(|t| t.w > 0.0) && p.tangents.iter().any(|t| t.w < 0.0));
}

#[test]
fn meshes_without_tangents_get_orthonormal_mikktspace_tangents() {
    let s = scene("DamagedHelmet/glTF-Binary/DamagedHelmet.glb");
    let p = &s.meshes[0].primitives[0];
    assert_eq!(p.tangent_source, TangentSource::Generated);
    assert!(p.uv0.is_some());
    for (t, n) in p.tangents.iter().zip(&p.normals) {
        assert!(is_unit(t.truncate(), 1e-5));
        assert!(t.truncate().dot(*n).abs() < 1e-5);
    }
    // Tangents follow +u: across each triangle, the tangent points where u grows.
    let uv = p.uv0.as_ref().unwrap();
    let mut agree = 0;
    let triangles = p.indices.chunks(3).count();
    for t in p.indices.chunks(3) {
        let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
        let (e1, e2) = (
            p.positions[b] - p.positions[a],
            p.positions[c] - p.positions[a],
        );
        let (d1, d2) = (uv[b] - uv[a], uv[c] - uv[a]);
        let det = d1.x * d2.y - d2.x * d1.y;
        if det.abs() < 1e-12 {
            continue;
        }
        let du = (e1 * d2.y - e2 * d1.y) / det;
        if du.dot(p.tangents[a].truncate()) > 0.0 {
            agree += 1;
        }
    }
    assert!(
        agree as f32 > 0.95 * triangles as f32,
        "{agree} of {triangles}"
    );
}

#[test]
fn damaged_helmet_textures_are_decoded_in_their_color_spaces() {
    let s = scene("DamagedHelmet/glTF-Binary/DamagedHelmet.glb");
    assert_eq!(s.textures.len(), 5);
    assert!(
        s.textures
            .iter()
            .all(|t| (t.width, t.height) == (2048, 2048))
    );
    let m = &s.materials[0];
    let space =
        |slot: &Option<kiln_scene::TextureSlot>| s.textures[slot.unwrap().texture].color_space;
    assert_eq!(space(&m.base_color_texture), ColorSpace::Srgb);
    assert_eq!(space(&m.emissive_texture), ColorSpace::Srgb);
    assert_eq!(space(&m.normal_texture), ColorSpace::Linear);
    assert_eq!(space(&m.occlusion_texture), ColorSpace::Linear);
    assert_eq!(space(&m.metallic_roughness_texture), ColorSpace::Linear);
    assert_eq!(m.emissive_factor, Vec3::ONE);
}

#[test]
fn water_bottle_shares_one_texture_for_occlusion_and_metal_roughness() {
    let s = scene("WaterBottle/glTF/WaterBottle.gltf");
    let m = &s.materials[0];
    assert_eq!(
        m.occlusion_texture.unwrap().texture,
        m.metallic_roughness_texture.unwrap().texture
    );
    assert_eq!(s.textures.len(), 4);
}

#[test]
fn alpha_modes_and_transparency() {
    let s = scene("AlphaBlendModeTest/glTF-Binary/AlphaBlendModeTest.glb");
    let modes: Vec<AlphaMode> = s.materials.iter().map(|m| m.alpha_mode).collect();
    assert!(modes.contains(&AlphaMode::Opaque));
    assert!(modes.contains(&AlphaMode::Blend));
    assert!(
        modes
            .iter()
            .any(|m| matches!(m, AlphaMode::Mask { cutoff } if *cutoff > 0.0 && *cutoff < 1.0))
    );
    assert!(s.features().has(kiln_graph::SceneFeature::Transparency));
    let helmet = scene("FlightHelmet/glTF/FlightHelmet.gltf");
    assert!(
        helmet
            .materials
            .iter()
            .any(|m| m.alpha_mode == AlphaMode::Blend)
    );
    assert_eq!(helmet.features().to_string(), "transparency");
    assert_eq!(
        scene("Box/glTF-Binary/Box.glb").features().to_string(),
        "none"
    );
}

#[test]
fn sampler_settings_and_double_sided() {
    let s = scene("TextureSettingsTest/glTF-Binary/TextureSettingsTest.glb");
    let samplers: Vec<_> = s
        .materials
        .iter()
        .filter_map(|m| m.base_color_texture)
        .map(|t| t.sampler)
        .collect();
    assert!(
        samplers
            .iter()
            .any(|s| s.wrap_v == Wrap::ClampToEdge && s.wrap_u == Wrap::Repeat)
    );
    assert!(
        samplers
            .iter()
            .any(|s| s.wrap_u == Wrap::ClampToEdge && s.wrap_v == Wrap::Repeat)
    );
    assert!(samplers.iter().any(|s| s.wrap_v == Wrap::MirroredRepeat));
    assert!(samplers.iter().any(|s| s.wrap_u == Wrap::MirroredRepeat));
    assert!(s.materials.iter().any(|m| m.double_sided));
    assert!(s.materials.iter().any(|m| !m.double_sided));
}

#[test]
fn second_uv_set_and_vertex_colors_are_read() {
    let s = scene("MultiUVTest/glTF-Binary/MultiUVTest.glb");
    let p = &s.meshes[0].primitives[0];
    assert!(p.uv0.is_some() && p.uv1.is_some());
    assert_ne!(p.uv0, p.uv1);
    assert!(s.materials[0].textures().any(|t| t.uv_set == 1));
    let s = scene("VertexColorTest/glTF-Binary/VertexColorTest.glb");
    let colors: Vec<Vec4> = s
        .meshes
        .iter()
        .flat_map(|m| &m.primitives)
        .filter_map(|p| p.colors.clone())
        .flatten()
        .collect();
    assert!(!colors.is_empty());
    assert!(
        colors
            .iter()
            .all(|c| c.min_element() >= 0.0 && c.max_element() <= 1.0)
    );
    assert!(
        colors.iter().any(|c| c.x > 0.9 && c.y < 0.1),
        "some vertices are red"
    );
}

#[test]
fn primitives_without_a_material_use_the_gltf_default() {
    let s = scene("MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb");
    let defaults: Vec<_> = s
        .materials
        .iter()
        .filter(|m| m.name == "glTF default")
        .collect();
    assert_eq!(defaults.len(), 1, "one shared default material per file");
    assert_eq!(
        (defaults[0].metallic_factor, defaults[0].roughness_factor),
        (1.0, 1.0)
    );
    assert_eq!(s.materials.len(), 98 + 1);
}

#[test]
fn texture_transforms_are_imported_with_the_files_values() {
    let s = scene("TextureTransformTest/glTF/TextureTransformTest.gltf");
    let transform = |name: &str| {
        let m = s.materials.iter().find(|m| m.name == name).unwrap();
        let slot = m.base_color_texture.unwrap();
        assert_eq!(slot.uv_set, 0, "{name}");
        slot.transform
    };
    let t = |offset: [f32; 2], rotation: f32, scale: [f32; 2]| UvTransform {
        offset: Vec2::from(offset),
        rotation,
        scale: Vec2::from(scale),
    };
    assert_eq!(transform("Offset U"), t([0.5, 0.0], 0.0, [1.0, 1.0]));
    assert_eq!(transform("Offset V"), t([0.0, 0.5], 0.0, [1.0, 1.0]));
    assert_eq!(transform("Offset UV"), t([0.5, 0.5], 0.0, [1.0, 1.0]));
    assert_eq!(
        transform("Rotation"),
        t([0.0, 0.0], std::f32::consts::FRAC_PI_8, [1.0, 1.0])
    );
    assert_eq!(transform("Scale"), t([0.0, 0.0], 0.0, [1.5, 1.5]));
    assert_eq!(transform("All"), t([-0.2, -0.1], 0.3, [1.5, 1.5]));
    // The markers carry no transform.
    assert_eq!(transform("Correct"), UvTransform::IDENTITY);
}

/// The mesh UV (TEXCOORD_0) at world point `world` on the flat quad drawn by `entity`:
/// the affine map through the corners of its first triangle, exact on a parallelogram.
fn quad_uv(s: &Scene, entity: &kiln_scene::Entity, world: Vec3) -> Vec2 {
    let p = &s.meshes[entity.mesh.unwrap()].primitives[0];
    let uv = p.uv0.as_ref().unwrap();
    let [i, j, k] = [0, 1, 2].map(|n| p.indices[n] as usize);
    let local = entity.world.inverse().transform_point3(world);
    let a = p.positions[i];
    let (e1, e2) = (
        (p.positions[j] - a).truncate(),
        (p.positions[k] - a).truncate(),
    );
    let d = (local - a).truncate();
    let det = e1.perp_dot(e2);
    let (x, y) = (d.perp_dot(e2) / det, e1.perp_dot(d) / det);
    uv[i] + (uv[j] - uv[i]) * x + (uv[k] - uv[i]) * y
}

/// The model's own reference: its "Correct" marker on each arrow quad sits where the arrow's
/// tip lands with the transform applied, and its "Not Supported" marker where the tip is in
/// the untransformed texture. So the imported transform must take the mesh UV under the
/// correct marker to the texture UV under the not-supported one; the opposite rotation
/// (the model's "Error" marker) must not.
#[test]
fn texture_transforms_take_the_correct_markers_to_the_arrow_tip() {
    let s = scene("TextureTransformTest/glTF/TextureTransformTest.gltf");
    let entity = |name: &str| s.entity_named(name).unwrap();
    let at = |name: &str| entity(name).world.w_axis.truncate();
    let transform = |name: &str| {
        let m = &s.materials[s.meshes[entity(name).mesh.unwrap()].primitives[0].material];
        m.base_color_texture.unwrap().transform
    };
    let rotation = entity("Rotation");
    let tip = quad_uv(s, rotation, at("Rotation - Not Supported"));
    assert!(
        (tip - Vec2::splat(0.778)).abs().max_element() < 1e-3,
        "{tip}"
    );
    // The marker meshes are 0.1 to 0.15 across; the "All" marker is placed to about 0.03.
    let tolerance = 0.04;
    for (quad, marker) in [
        ("Rotation", "Rotation - Correct"),
        ("Scale", "Scale - Correct"),
        ("All", "All - Correct"),
    ] {
        let uv = quad_uv(s, entity(quad), at(marker));
        let read = transform(quad).apply(uv);
        assert!(
            (read - tip).length() < tolerance,
            "{quad}: the correct marker reads {read}, the tip is at {tip}"
        );
        assert!(
            (uv - tip).length() > 3.0 * tolerance,
            "{quad}: without the transform it would not"
        );
    }
    let reversed = UvTransform {
        rotation: -transform("Rotation").rotation,
        ..transform("Rotation")
    };
    let uv = quad_uv(s, rotation, at("Rotation - Correct"));
    assert!((reversed.apply(uv) - tip).length() > 3.0 * tolerance);
    // The opposite rotation takes the error marker to the tip instead.
    let error_uv = quad_uv(s, rotation, at("Rotation - Error"));
    assert!((reversed.apply(error_uv) - tip).length() < tolerance);
}

#[test]
fn the_lamps_glass_is_transmissive_with_its_texture() {
    let lamp = scene("LightsPunctualLamp/glTF/LightsPunctualLamp.gltf");
    let glass: Vec<_> = lamp
        .materials
        .iter()
        .filter(|m| m.transmission.transmits())
        .collect();
    assert_eq!(
        glass.len(),
        1,
        "one material of the lamp uses KHR_materials_transmission"
    );
    let t = glass[0].transmission;
    assert_eq!(t.factor, 1.0);
    let texture = t.texture.expect("the glass's transmission texture");
    assert_eq!(
        lamp.textures[texture.texture].color_space,
        kiln_scene::ColorSpace::Linear
    );
    assert!(glass[0].drawn_blended());
    assert!(lamp.features().has(kiln_graph::SceneFeature::Transparency));
}
