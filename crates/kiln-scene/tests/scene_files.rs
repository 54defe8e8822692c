//! `*.scene.ron`: every construct of the format, the shipped scenes in assets/scenes, and
//! the HDR environment.

mod support;

use glam::{Mat4, Vec3, Vec4};
use kiln_graph::{SceneFeature, SceneFeatures};
use kiln_scene::environment::DEFAULT_PREFILTER_SAMPLES;
use kiln_scene::{
    AlphaMode, ColorSpace, Environment, Filter, LightKind, Projection, Scene, SceneSummary,
    ShadowSettings, Wrap, load, parse_scene_text,
};
use std::path::Path;

fn parse(text: &str) -> Scene {
    parse_scene_text(text, Path::new("inline.scene.ron")).unwrap_or_else(|e| panic!("{e}"))
}

fn entity<'a>(s: &'a Scene, name: &str) -> &'a kiln_scene::Entity {
    s.entity_named(name)
        .unwrap_or_else(|| panic!("no entity `{name}`"))
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[test]
fn transforms_compose_down_the_hierarchy() {
    let s = parse(
        r#"
        // Comments are allowed.
        Scene(entities: [
            Entity(
                name: "parent",
                translation: (10, 0, 0),
                rotation: Euler(yaw: 90),
                scale: (2, 2, 2),
                children: [
                    Entity(name: "child", translation: (0, 0, -1), children: [
                        Entity(name: "grandchild", rotation: Quat(0, 0, 0, 5)),
                    ]),
                ],
            ),
            Entity(name: "explicit_some", translation: Some((1, 2, 3))),
            Entity(name: "looker", translation: (0, 5, 5), look_at: (0, 0, 0)),
            Entity(name: "tilted", rotation: Euler(pitch: -30)),
        ])"#,
    );
    let parent = entity(&s, "parent");
    let child = entity(&s, "child");
    let grandchild = entity(&s, "grandchild");
    assert_eq!(child.parent, Some(0));
    assert_eq!(parent.children, vec![1]);
    // Yaw 90 turns -Z to -X, and the parent's scale doubles the offset.
    assert!(close(
        child.world.w_axis.truncate(),
        Vec3::new(8.0, 0.0, 0.0)
    ));
    // Quat(0,0,0,5) is normalized to the identity: the grandchild sits on the child.
    assert!(grandchild.world.abs_diff_eq(child.world, 1e-5));
    assert_eq!(
        entity(&s, "explicit_some").local,
        Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))
    );
    let looker = entity(&s, "looker").world;
    let forward = looker.transform_vector3(Vec3::NEG_Z);
    assert!(close(forward, Vec3::new(0.0, -1.0, -1.0).normalize()));
    let tilted = entity(&s, "tilted").world.transform_vector3(Vec3::NEG_Z);
    assert!(
        (tilted.y + 0.5).abs() < 1e-5,
        "pitch -30 looks down: {tilted}"
    );
}

#[test]
fn procedural_shapes_with_shared_meshes() {
    let s = parse(
        r#"Scene(
            materials: {"a": Material(), "b": Material(metallic: 1.0)},
            entities: [
                Entity(name: "plane", mesh: Plane(size: (4, 2), subdivisions: 4)),
                Entity(name: "cube", mesh: Cube(size: (1, 2, 3)), material: "a"),
                Entity(name: "ball1", mesh: Sphere(radius: 2, segments: 12, rings: 6), material: "a"),
                Entity(name: "ball2", mesh: Sphere(radius: 2, segments: 12, rings: 6), material: "a"),
                Entity(name: "ball3", mesh: Sphere(radius: 2, segments: 12, rings: 6), material: "b"),
                Entity(name: "hills", mesh: Terrain(size: (50, 50), resolution: 16, height: 5, octaves: 4, seed: 3)),
            ],
        )"#,
    );
    let mesh = |name: &str| &s.meshes[entity(&s, name).mesh.unwrap()];
    let plane = &mesh("plane").primitives[0];
    assert_eq!((plane.vertex_count(), plane.triangle_count()), (25, 32));
    assert_eq!(plane.bounds.max, Vec3::new(2.0, 0.0, 1.0));
    let cube = &mesh("cube").primitives[0];
    assert_eq!((cube.vertex_count(), cube.triangle_count()), (24, 12));
    assert_eq!(cube.bounds.max, Vec3::new(0.5, 1.0, 1.5));
    let ball = &mesh("ball1").primitives[0];
    assert_eq!(ball.vertex_count(), 13 * 7);
    assert!((ball.bounds.max.y - 2.0).abs() < 1e-6);
    // The same shape with the same material is one mesh; another material is another.
    assert_eq!(entity(&s, "ball1").mesh, entity(&s, "ball2").mesh);
    assert_ne!(entity(&s, "ball1").mesh, entity(&s, "ball3").mesh);
    assert_eq!(s.meshes.len(), 5);
    assert_eq!(s.mesh_instances(), 6);
    let hills = &mesh("hills").primitives[0];
    assert_eq!(hills.vertex_count(), 17 * 17);
    assert!(hills.positions.iter().all(|p| (0.0..=5.0).contains(&p.y)));
    // Unnamed materials get the scene default, once.
    assert_eq!(
        s.materials.iter().filter(|m| m.name == "default").count(),
        1
    );
    // Every procedural mesh has orthonormal tangents.
    for p in s.meshes.iter().flat_map(|m| &m.primitives) {
        for (t, n) in p.tangents.iter().zip(&p.normals) {
            assert!(support::is_unit(t.truncate(), 1e-4) && t.truncate().dot(*n).abs() < 1e-4);
        }
    }
    // Terrain is deterministic: the same text gives the same heights; another seed does not.
    let again = parse(
        r#"Scene(entities: [Entity(name: "hills", mesh: Terrain(size: (50, 50), resolution: 16, height: 5, octaves: 4, seed: 3))])"#,
    );
    assert_eq!(again.meshes[0].primitives[0].positions, hills.positions);
    let other = parse(
        r#"Scene(entities: [Entity(name: "hills", mesh: Terrain(size: (50, 50), resolution: 16, height: 5, octaves: 4, seed: 4))])"#,
    );
    assert_ne!(other.meshes[0].primitives[0].positions, hills.positions);
}

#[test]
fn materials_textures_and_samplers() {
    let dir = support::scratch("materials");
    std::fs::write(dir.join("t.png"), support::png_2x2()).unwrap();
    let path = dir.join("m.scene.ron");
    std::fs::write(
        &path,
        r#"Scene(
            materials: {
                "full": Material(
                    base_color: (0.5, 0.25, 1.0, 0.75),
                    base_color_texture: Texture(path: "t.png", sampler: Sampler(wrap_u: ClampToEdge, wrap_v: MirroredRepeat, mag_filter: Nearest, min_filter: Nearest, mipmaps: Off)),
                    metallic: 0.9,
                    roughness: 0.1,
                    metallic_roughness_texture: Texture(path: "t.png", uv_set: 1),
                    normal_texture: Texture(path: "t.png"),
                    normal_scale: 0.5,
                    occlusion_texture: Texture(path: "t.png"),
                    occlusion_strength: 0.8,
                    emissive: (2, 1, 0),
                    emissive_texture: Texture(path: "t.png"),
                    alpha_mode: Mask(cutoff: 0.3),
                    double_sided: true,
                ),
                "glass": Material(alpha_mode: Blend),
                "unused_glass": Material(alpha_mode: Blend),
                "diamond": Material(ior: 2.4, specular: 0.5, specular_color: (1.0, 0.5, 2.0), transmission: 0.25),
                "opaque": Material(alpha_mode: Opaque),
            },
            entities: [
                Entity(name: "a", mesh: Cube(), material: "full"),
                Entity(name: "b", mesh: Cube(), material: "opaque"),
            ],
        )"#,
    )
    .unwrap();
    let s = load(&path).unwrap();
    let diamond = s.materials.iter().find(|m| m.name == "diamond").unwrap();
    assert_eq!(
        (
            diamond.specular.ior,
            diamond.specular.factor,
            diamond.specular.color_factor
        ),
        (2.4, 0.5, Vec3::new(1.0, 0.5, 2.0))
    );
    assert_eq!(diamond.transmission.factor, 0.25);
    assert!(diamond.drawn_blended());
    let m = s.materials.iter().find(|m| m.name == "full").unwrap();
    assert_eq!(m.base_color_factor, Vec4::new(0.5, 0.25, 1.0, 0.75));
    assert_eq!((m.metallic_factor, m.roughness_factor), (0.9, 0.1));
    assert_eq!((m.normal_scale, m.occlusion_strength), (0.5, 0.8));
    assert_eq!(m.emissive_factor, Vec3::new(2.0, 1.0, 0.0));
    assert_eq!(m.alpha_mode, AlphaMode::Mask { cutoff: 0.3 });
    assert!(m.double_sided);
    let base = m.base_color_texture.unwrap();
    assert_eq!(
        (base.sampler.wrap_u, base.sampler.wrap_v),
        (Wrap::ClampToEdge, Wrap::MirroredRepeat)
    );
    assert_eq!(
        (base.sampler.mag_filter, base.sampler.min_filter),
        (Filter::Nearest, Filter::Nearest)
    );
    assert_eq!(base.sampler.mipmap_filter, None);
    assert_eq!(m.metallic_roughness_texture.unwrap().uv_set, 1);
    assert_eq!(
        m.normal_texture.unwrap().sampler.mipmap_filter,
        Some(Filter::Linear)
    );
    // One image, decoded once per color space.
    assert_eq!(s.textures.len(), 2);
    assert_eq!(s.textures[base.texture].color_space, ColorSpace::Srgb);
    assert_eq!(m.emissive_texture.unwrap().texture, base.texture);
    let linear = m.normal_texture.unwrap().texture;
    assert_eq!(s.textures[linear].color_space, ColorSpace::Linear);
    assert_eq!(m.occlusion_texture.unwrap().texture, linear);
    assert_eq!(s.textures[linear].texel(1, 1), [192, 208, 224, 240]);
    // Blend materials nobody draws with do not make the scene transparent.
    assert!(!s.features().has(SceneFeature::Transparency));
    let s = parse(
        r#"Scene(materials: {"glass": Material(alpha_mode: Blend)}, entities: [Entity(name: "w", mesh: Plane(), material: "glass")])"#,
    );
    assert_eq!(s.features().to_string(), "transparency");
    // A drawn transmissive material is drawn with the blended ones.
    let s = parse(
        r#"Scene(materials: {"glass": Material(transmission: 1.0)}, entities: [Entity(name: "w", mesh: Plane(), material: "glass")])"#,
    );
    assert_eq!(s.features().to_string(), "transparency");
}

#[test]
fn lights_cameras_environment_and_volumes() {
    let s = parse(
        r#"Scene(
            entities: [
                Entity(name: "sun", rotation: Euler(pitch: -90), light: Directional(illuminance: 50000, shadows: Shadows(cascades: 3, split_lambda: 0.5, normal_bias: 0.5, max_distance: 80))),
                Entity(name: "moon", light: Directional(color: (0.5, 0.5, 0.6), illuminance: 0.3)),
                Entity(name: "bulb", translation: (1, 2, 3), light: Point(color: (1, 0.5, 0.25), intensity: 60, range: 8)),
                Entity(name: "torch", translation: (0, 4, 0), look_at: (0, 0, 0), light: Spot(intensity: 500, inner_cone_degrees: 10, outer_cone_degrees: 30)),
                Entity(name: "eye", camera: Perspective()),
                Entity(name: "finite", camera: Perspective(fov_y_degrees: 90, near: 0.5, far: 50, aspect_ratio: 2, reversed_z: false)),
                Entity(name: "plan_view", camera: Orthographic(xmag: 20, ymag: 10, near: 0, far: 500)),
            ],
            environment: Sky(),
            clouds: Clouds(bottom: 1200, top: 3000, coverage: 0.6, density: 0.03, shape_scale: 0.0002, detail_scale: 0.004),
            fog: Fog(density: 0.01, height_falloff: 0.2, base_height: -5, albedo: (0.8, 0.85, 0.9)),
        )"#,
    );
    let light = |name: &str| s.lights.iter().find(|l| l.name == name).unwrap();
    assert_eq!(
        light("sun").kind,
        LightKind::Directional {
            shadows: Some(ShadowSettings {
                cascades: Some(3),
                split_lambda: Some(0.5),
                normal_bias: Some(0.5),
                max_distance: Some(80.0)
            })
        }
    );
    assert!(
        close(light("sun").direction, Vec3::NEG_Y),
        "pitch -90 shines straight down"
    );
    assert_eq!(light("moon").kind, LightKind::Directional { shadows: None });
    assert_eq!(light("bulb").kind, LightKind::Point { range: Some(8.0) });
    assert_eq!(light("bulb").position, Vec3::new(1.0, 2.0, 3.0));
    assert_eq!(light("bulb").color, Vec3::new(1.0, 0.5, 0.25));
    let LightKind::Spot {
        inner_cone,
        outer_cone,
        range,
    } = light("torch").kind
    else {
        panic!("spot")
    };
    assert!(
        (inner_cone - 10f32.to_radians()).abs() < 1e-6
            && (outer_cone - 30f32.to_radians()).abs() < 1e-6
    );
    assert_eq!(range, None);
    assert!(close(light("torch").direction, Vec3::NEG_Y));

    let camera = |name: &str| s.cameras.iter().find(|c| c.name == name).unwrap();
    assert_eq!(
        camera("eye").projection,
        Projection::perspective(60f32.to_radians(), 0.1)
    );
    assert!(matches!(
        camera("finite").projection,
        Projection::Perspective {
            far: Some(50.0),
            aspect_ratio: Some(2.0),
            reversed_z: false,
            ..
        }
    ));
    assert!(matches!(
        camera("plan_view").projection,
        Projection::Orthographic {
            xmag: 20.0,
            ymag: 10.0,
            reversed_z: true,
            ..
        }
    ));
    assert_eq!(
        s.cameras[0].name, "eye",
        "cameras keep file order; the first is the main one"
    );

    assert!(matches!(s.environment, Some(Environment::Sky(sky)) if sky.turbidity == 2.5));
    let clouds = s.clouds.unwrap();
    assert_eq!(
        (clouds.bottom, clouds.top, clouds.coverage),
        (1200.0, 3000.0, 0.6)
    );
    let fog = s.fog.unwrap();
    assert_eq!(
        (fog.density, fog.height_falloff, fog.base_height),
        (0.01, 0.2, -5.0)
    );
    assert_eq!(fog.albedo, Vec3::new(0.8, 0.85, 0.9));
    let f = s.features();
    let expected: SceneFeatures = [
        SceneFeature::LocalLights,
        SceneFeature::Sun,
        SceneFeature::SunShadows,
        SceneFeature::Clouds,
        SceneFeature::Fog,
    ]
    .into_iter()
    .collect();
    assert_eq!(f, expected, "{f}");
}

#[test]
fn features_need_what_they_name() {
    let features = |text: &str| parse(text).features().to_string();
    assert_eq!(features("Scene()"), "none");
    assert_eq!(
        features(r#"Scene(entities: [Entity(name: "s", light: Directional())])"#),
        "sun"
    );
    assert_eq!(
        features(r#"Scene(entities: [Entity(name: "s", light: Directional(shadows: Shadows()))])"#),
        "sun, sun_shadows"
    );
    assert_eq!(
        features(r#"Scene(entities: [Entity(name: "p", light: Spot())])"#),
        "local_lights"
    );
    assert_eq!(features("Scene(fog: Fog())"), "fog");
    assert_eq!(features("Scene(clouds: Clouds())"), "clouds");
    assert_eq!(
        features("Scene(environment: Sky())"),
        "none",
        "an analytic sky is no map"
    );
}

#[test]
fn hdr_environment_is_decoded_to_f32() {
    let dir = support::scratch("hdr");
    let path = dir.join("env.scene.ron");
    let hdr = support::assets().join("hdr/spiaggia_di_mondello_1k.hdr");
    std::fs::write(
        &path,
        format!(
            "Scene(environment: Hdr(path: {:?}, intensity: 0.5, rotation_degrees: 90))",
            hdr.display().to_string()
        ),
    )
    .unwrap();
    let s = load(&path).unwrap();
    let Some(Environment::Map(map)) = &s.environment else {
        panic!("an HDR map")
    };
    assert_eq!((map.width, map.height), (1024, 512));
    assert_eq!(map.rgb.len(), 1024 * 512);
    assert!(map.rgb.iter().flatten().all(|v| v.is_finite() && *v >= 0.0));
    // A very bright sun (about 7.1e4) over a sky around 1: a real high dynamic range.
    let peak = map.peak_luminance();
    assert!((5.0e4..1.0e5).contains(&peak), "{peak}");
    let sky = map.texel(512, 64);
    assert!(sky.iter().all(|v| *v > 0.05 && *v < 50.0), "{sky:?}");
    assert_eq!(map.intensity, 0.5);
    assert!((map.rotation - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
    assert_eq!(map.prefilter_samples, DEFAULT_PREFILTER_SAMPLES);
    assert_eq!(s.features().to_string(), "environment_map");
}

#[test]
fn an_environment_maps_prefilter_samples_are_one_count_or_one_per_level() {
    let dir = support::scratch("hdr-samples");
    let hdr = support::assets().join("hdr/quarry_01_1k.hdr");
    let samples = |field: &str| {
        let path = dir.join("env.scene.ron");
        std::fs::write(
            &path,
            format!(
                "Scene(environment: Hdr(path: {:?}{field}))",
                hdr.display().to_string()
            ),
        )
        .unwrap();
        let s = load(&path).unwrap();
        let Some(Environment::Map(map)) = &s.environment else {
            panic!("an HDR map")
        };
        map.prefilter_samples
    };
    assert_eq!(samples(""), DEFAULT_PREFILTER_SAMPLES);
    assert_eq!(samples(", prefilter_samples: 64"), [64; 5]);
    assert_eq!(
        samples(", prefilter_samples: (1, 2, 3, 4, 1024)"),
        [1, 2, 3, 4, 1024]
    );
}

#[test]
fn courtyard_scene() {
    let s = load(&support::scenes().join("courtyard.scene.ron")).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let f = s.features();
    assert_eq!(f.to_string(), "local_lights, sun, sun_shadows");
    let summary = SceneSummary::of(&s);
    assert_eq!(summary.lights.directional, 1);
    assert_eq!(summary.lights.point, 3);
    assert_eq!(summary.lights.spot, 1);
    assert_eq!(summary.cameras.perspective, 1);
    assert_eq!(summary.textures, 1);
    assert!(matches!(s.environment, Some(Environment::Sky(_))));
    let bounds = s.world_bounds().unwrap();
    assert_eq!(
        (bounds.min, bounds.max),
        (Vec3::new(-15.0, 0.0, -15.0), Vec3::new(15.0, 3.5, 15.0))
    );
    // The orb sits on its pillar: 1.25 + 1.75.
    let orb = entity(&s, "pillar_orb");
    assert_eq!(
        orb.parent,
        Some(s.entities.iter().position(|e| e.name == "pillar").unwrap())
    );
    assert!(close(
        orb.world.w_axis.truncate(),
        Vec3::new(0.0, 3.0, -6.0)
    ));
    // The sun shines from its position towards the origin.
    let sun = s.lights.iter().find(|l| l.name == "sun").unwrap();
    assert!(close(
        sun.direction,
        -Vec3::new(20.0, 30.0, 15.0).normalize()
    ));
    // The camera sees the courtyard centre.
    let camera = &s.cameras[0];
    let to_centre = (Vec3::new(0.0, 1.0, -2.0) - camera.position()).normalize();
    assert!(close(camera.forward(), to_centre));
}

#[test]
fn helmets_scene() {
    let s = load(&support::scenes().join("helmets.scene.ron")).unwrap();
    assert_eq!(
        s.features().to_string(),
        "local_lights, sun, sun_shadows, transparency, environment_map"
    );
    // Every extension of its models is read (the lamp's transmission too).
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let summary = SceneSummary::of(&s);
    assert_eq!((summary.lights.directional, summary.lights.point), (1, 5));
    assert_eq!(summary.meshes, 1 + 6 + 1 + 3);
    // The lamp's lights are where the lamp file puts them, moved with the lamp entity.
    let lamp_alone = load(&support::model(
        "LightsPunctualLamp/glTF/LightsPunctualLamp.gltf",
    ))
    .unwrap();
    let lamp_index = s.entities.iter().position(|e| e.name == "lamp").unwrap();
    let lamp = s.entities[lamp_index].world;
    for original in &lamp_alone.lights {
        let placed = s.lights.iter().find(|l| l.name == original.name).unwrap();
        assert!(
            close(placed.position, lamp.transform_point3(original.position)),
            "{}",
            placed.name
        );
        // Its node hangs under the lamp entity.
        assert_eq!(s.entities[placed.entity].parent, Some(lamp_index));
    }
    // The helmets hang under their entities, scaled and turned by them.
    let flight = s
        .entities
        .iter()
        .position(|e| e.name == "flight_helmet")
        .unwrap();
    let roots_of_model: Vec<_> = s
        .entities
        .iter()
        .filter(|e| e.parent == Some(flight))
        .collect();
    assert_eq!(roots_of_model.len(), 6);
    let bounds = s.world_bounds().unwrap();
    assert!(
        bounds.min.y > -1e-3,
        "everything stands on the floor: {bounds:?}"
    );
    let Some(Environment::Map(map)) = &s.environment else {
        panic!("HDR environment")
    };
    assert_eq!((map.width, map.height), (1024, 512));
    assert_eq!(s.cameras.len(), 1);
}

/// Every `ron` example in docs/scene-format.md loads, read as if it were a file in
/// assets/scenes (so its relative paths resolve like the shipped scenes').
#[test]
fn every_example_in_the_format_doc_loads() {
    let doc_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scene-format.md");
    let doc = std::fs::read_to_string(doc_path).unwrap();
    let mut examples = 0;
    for (i, block) in doc.split("```ron\n").skip(1).enumerate() {
        let text = block.split("```").next().unwrap();
        let as_if = support::scenes().join(format!("doc-example-{i}.scene.ron"));
        if let Err(e) = parse_scene_text(text, &as_if) {
            panic!("example {i} fails: {e}\n{text}");
        }
        examples += 1;
    }
    assert!(examples >= 10, "{examples} examples");
}

#[test]
fn a_model_placed_twice_shares_its_meshes_and_textures() {
    let s = parse_scene_text(
        r#"Scene(entities: [
            Entity(name: "left", translation: (-2, 0, 0), model: "../../../shared/assets/gltf/WaterBottle/glTF/WaterBottle.gltf"),
            Entity(name: "right", translation: (2, 0, 0), model: "../../../shared/assets/gltf/WaterBottle/glTF/WaterBottle.gltf"),
        ])"#,
        &support::scenes().join("twice.scene.ron"),
    )
    .unwrap();
    assert_eq!(
        s.entities.len(),
        2 + 2,
        "each placement adds the bottle's node"
    );
    assert_eq!((s.meshes.len(), s.mesh_instances()), (1, 2));
    assert_eq!((s.materials.len(), s.textures.len()), (1, 4));
    let centres: Vec<f32> = s
        .entities
        .iter()
        .filter(|e| e.mesh.is_some())
        .map(|e| e.world.w_axis.x)
        .collect();
    assert_eq!(centres, [-2.0, 2.0]);
}
