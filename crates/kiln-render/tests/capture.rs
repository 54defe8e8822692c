//! Captures of a live frame's textures: the copy made right after the last writer holds
//! what a plan that reads the resource back (and so never shares its memory later) holds
//! after the frame, where the aliased texture itself holds another resource by then.
//!
//! No shipped graph shares a texture's memory on the courtyard: every pair of transients of
//! one descriptor overlaps at the pass that reads one and writes the other. The graph here
//! is forward_plus with its AO widened to Rg16Float by a blit before forward shading, so
//! the widened AO, first written after GTAO's last read of the normals, takes the normals'
//! texture.

mod support;

use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::commands::{Command, Commands};
use kiln_render::generic::GenericShaders;
use kiln_render::preview::{Preview, PreviewSettings};
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use kiln_scene::scene::Scene;

const GRAPH: &str = r#"Graph(
    extends: "forward_plus.graph.ron",
    name: "forward_plus_wide_ao",
    resources: {"ao_rg": Texture(format: Rg16Float, size: Output)},
    passes: [
        Pass(name: "ao_widen", kind: "blit", reads: {"ao": Sampled}, writes: {"ao_rg": Color(DontCare)}),
    ],
    overrides: {
        "forward": Patch(
            reads: {
                "depth": DepthReadOnly,
                "ao_rg": Optional(Sampled),
                "shadow_map": Optional(Sampled(Depth)),
                "light_grid": Optional(StorageRead),
            },
            slots: {"ao": "ao_rg", "shadows": "shadow_map", "light_grid": "light_grid"},
        ),
    },
)"#;

const SIZE: (u32, u32) = (160, 90);

struct Rig {
    gpu: Gpu,
    scene: Scene,
    gpu_scene: GpuScene,
}

impl Rig {
    fn new() -> Rig {
        Rig::on(support::shipped_scene("courtyard.scene.ron"))
    }

    fn on(scene: Scene) -> Rig {
        let gpu = support::gpu();
        let gpu_scene = GpuScene::new(&gpu, &scene);
        Rig {
            gpu,
            scene,
            gpu_scene,
        }
    }

    fn options(&self, read_back: &[&str], capture: &[&str]) -> CompileOptions {
        CompileOptions {
            capture: capture.iter().map(|s| s.to_string()).collect(),
            ..support::options(SIZE, Some(&self.scene), read_back)
        }
    }

    /// The test graph's executor.
    fn executor(&self, options: &CompileOptions, previous: Option<Executor>) -> Executor {
        self.executor_of(GRAPH, options, previous)
    }

    /// The executor of graph `text`, read as a file of `graphs/` so its base is found.
    fn executor_of(
        &self,
        text: &str,
        options: &CompileOptions,
        previous: Option<Executor>,
    ) -> Executor {
        let mut sources = Sources::new();
        let mut diags = Diagnostics::default();
        let name = support::root().join("graphs/under_test.graph.ron");
        let desc = parse_graph_text(&name.display().to_string(), text, &mut sources, &mut diags)
            .unwrap_or_else(|| panic!("{diags:#?}"));
        let plan = compile(&desc, options, &mut diags).unwrap_or_else(|| panic!("{diags:#?}"));
        let mut library = kiln_shader::ShaderLibrary::new(support::root().join("shaders"));
        let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
        assert!(!diags.has_errors(), "{diags:#?}");
        let inputs = ExecutorInputs {
            scene: Some(&self.gpu_scene),
            shaders,
        };
        Executor::new(&self.gpu, plan, &kinds::builtin(), &inputs, previous)
            .unwrap_or_else(|e| panic!("{e}"))
    }

    fn view(&self) -> FrameView {
        FrameView::of_scene(&self.gpu_scene, SIZE.0, SIZE.1)
    }

    fn render(&self, exec: &mut Executor) {
        exec.render(&self.gpu, Some(&self.gpu_scene), &self.view())
            .unwrap_or_else(|e| panic!("{e}"));
    }

    fn bytes(&self, texture: &wgpu::Texture) -> Vec<u8> {
        read_texture(&self.gpu, texture).unwrap().bytes
    }
}

/// The resources that share `resource`'s texture in the executor's plan, itself included.
fn sharing<'p>(exec: &'p Executor, resource: &str) -> &'p [kiln_graph::plan::Name] {
    let r = exec
        .plan
        .resources
        .iter()
        .find(|r| *r.name == *resource)
        .unwrap();
    &exec.plan.physical_textures[r.physical_slot.unwrap() as usize].resources
}

/// Texels of `texel` bytes each that differ between two images.
fn differing(a: &[u8], b: &[u8], texel: usize) -> usize {
    a.chunks_exact(texel)
        .zip(b.chunks_exact(texel))
        .filter(|(x, y)| x != y)
        .count()
}

#[test]
fn a_capture_holds_what_the_writer_left_where_the_shared_texture_does_not() {
    let rig = Rig::new();
    let captured = ["normals", "depth", "shadow_map"];
    let mut exec = rig.executor(&rig.options(&["ldr"], &captured), None);
    assert_eq!(
        sharing(&exec, "normals"),
        ["normals".into(), "ao_rg".into()],
        "the normals' memory is shared with the widened AO"
    );
    for name in captured {
        exec.capture(&rig.gpu, name)
            .unwrap_or_else(|e| panic!("{e}"));
    }
    rig.render(&mut exec);
    // The plan that reads them back keeps their memory to the end of the frame.
    let mut reading = rig.executor(
        &rig.options(&["ldr", "normals", "depth", "shadow_map"], &[]),
        None,
    );
    assert_eq!(sharing(&reading, "normals"), ["normals".into()]);
    rig.render(&mut reading);

    let reference = rig.bytes(reading.texture("normals").unwrap());
    let texels = (SIZE.0 * SIZE.1) as usize;
    let distinct: std::collections::HashSet<&[u8]> = reference.chunks_exact(4).collect();
    assert!(
        distinct.len() > 50,
        "the normals vary: {} values",
        distinct.len()
    );
    let copy = rig.bytes(exec.captured_texture("normals").unwrap());
    assert_eq!(differing(&copy, &reference, 4), 0);
    // Known-bad: the shared texture itself, read after the frame, holds the widened AO.
    let shared = rig.bytes(exec.texture("normals").unwrap());
    let wrong = differing(&shared, &reference, 4);
    assert!(wrong > texels / 2, "only {wrong} of {texels} texels differ");

    for (name, texel) in [("depth", 4), ("shadow_map", 4)] {
        let reference = rig.bytes(reading.texture(name).unwrap());
        let copy = rig.bytes(exec.captured_texture(name).unwrap());
        assert_eq!(differing(&copy, &reference, texel), 0, "{name}");
    }
    // The capture's copies leave the frame as it was.
    assert_eq!(
        rig.bytes(exec.texture("ldr").unwrap()),
        rig.bytes(reading.texture("ldr").unwrap())
    );

    // The captured reversed-Z depth, previewed with its default settings, is the CPU's
    // mapping of the depth read back: the depth sample type on a real frame.
    let depth_texture = exec.captured_texture("depth").unwrap();
    let depth: Vec<f64> = read_texture(&rig.gpu, depth_texture)
        .unwrap()
        .bytes
        .chunks_exact(4)
        .map(|b| f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])))
        .collect();
    let settings = PreviewSettings::default_for(depth_texture.format());
    let preview = Preview::new(&rig.gpu.device);
    let shown = preview_bytes(&rig.gpu, &preview, depth_texture, &settings);
    let mut off = 0;
    for (d, p) in depth.iter().zip(shown.chunks_exact(4)) {
        let srgb = if *d <= 0.003_130_8 {
            d * 12.92
        } else {
            1.055 * d.powf(1.0 / 2.4) - 0.055
        };
        let want = (srgb.clamp(0.0, 1.0) * 255.0).round() as u8;
        if p[0].abs_diff(want) > 1 || p[0] != p[1] || p[0] != p[2] {
            off += 1;
        }
    }
    assert_eq!(off, 0);
    let mut lit: Vec<u8> = shown
        .chunks_exact(4)
        .map(|p| p[0])
        .filter(|&v| v > 0)
        .collect();
    lit.sort_unstable();
    let surfaces: Vec<f64> = depth.iter().copied().filter(|&d| d > 0.0).collect();
    assert!(!lit.is_empty() && !surfaces.is_empty());
    let (near, far) = surfaces
        .iter()
        .fold((0f64, 1f64), |(hi, lo), &d| (hi.max(d), lo.min(d)));
    eprintln!(
        "surface depth {far:.4}..{near:.4} ({} of {texels} texels), linear bytes {:.1}..{:.1}, \
         previewed {}..{} (median {})",
        surfaces.len(),
        far * 255.0,
        near * 255.0,
        lit[0],
        lit[lit.len() - 1],
        lit[lit.len() / 2]
    );
}

fn preview_bytes(
    gpu: &Gpu,
    preview: &Preview,
    source: &wgpu::Texture,
    settings: &PreviewSettings,
) -> Vec<u8> {
    let target = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("capture preview"),
        size: wgpu::Extent3d {
            width: source.width(),
            height: source.height(),
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    preview
        .convert(&gpu.device, &mut encoder, source, settings, &view)
        .unwrap();
    gpu.queue.submit([encoder.finish()]);
    read_texture(gpu, &target).unwrap().bytes
}

/// The labels of the wgpu passes begun, with a `copy` for each capture copy, in order.
fn stream(commands: &Commands<'_>) -> Vec<String> {
    commands
        .as_slice()
        .iter()
        .filter_map(|c| match c {
            Command::BeginRender { label, .. } | Command::BeginCompute { label, .. } => {
                Some(label.to_string())
            }
            Command::CopyLayer { .. } => Some("copy".to_string()),
            _ => None,
        })
        .collect()
}

#[test]
fn with_no_capture_the_commands_are_the_passes_alone() {
    let rig = Rig::new();
    let mut exec = rig.executor(&rig.options(&["ldr"], &["normals"]), None);
    exec.update(&rig.gpu, Some(&rig.gpu_scene), &rig.view())
        .unwrap();
    let mut commands = Commands::default();
    exec.prepare(Some(&rig.gpu_scene), &mut commands);
    let without = commands.len();
    let passes = stream(&commands);
    assert!(!passes.contains(&"copy".to_string()));
    drop(commands);

    exec.capture(&rig.gpu, "normals").unwrap();
    let mut commands = Commands::default();
    exec.prepare(Some(&rig.gpu_scene), &mut commands);
    assert_eq!(commands.len(), without + 1);
    // The prepass writes the normals; the copy follows it, before the pass after it.
    let with = stream(&commands);
    let copy = with.iter().position(|l| l == "copy").unwrap();
    assert_eq!(with[copy - 1], "prepass");
    assert_eq!(with[copy + 1], *exec.plan.passes[1].name);
    drop(commands);

    assert!(exec.release_capture("normals"));
    assert!(!exec.release_capture("normals"));
    let mut commands = Commands::default();
    exec.prepare(Some(&rig.gpu_scene), &mut commands);
    assert_eq!(commands.len(), without);
    assert_eq!(stream(&commands), passes);
    drop(commands);

    // The frame with a capture is the frame of a plan compiled without one.
    exec.capture(&rig.gpu, "normals").unwrap();
    rig.render(&mut exec);
    let mut plain = rig.executor(&rig.options(&["ldr"], &[]), None);
    rig.render(&mut plain);
    assert_eq!(
        rig.bytes(exec.texture("ldr").unwrap()),
        rig.bytes(plain.texture("ldr").unwrap())
    );
}

#[test]
fn a_capture_carries_over_a_replan_while_its_resource_can_be_copied() {
    let rig = Rig::new();
    let options = rig.options(&["ldr"], &["normals"]);
    let mut exec = rig.executor(&options, None);
    exec.capture(&rig.gpu, "normals").unwrap();
    rig.render(&mut exec);
    let first = rig.bytes(exec.captured_texture("normals").unwrap());

    let mut replanned = rig.executor(&options, Some(exec));
    assert_eq!(replanned.captures().collect::<Vec<_>>(), [("normals", 0)]);
    assert!(replanned.dropped_captures.is_empty());
    rig.render(&mut replanned);
    assert_eq!(
        rig.bytes(replanned.captured_texture("normals").unwrap()),
        first
    );

    // A plan that no longer lets the normals be copied drops the capture, saying why.
    let without = rig.executor(&rig.options(&["ldr"], &[]), Some(replanned));
    assert_eq!(without.captures().count(), 0);
    assert_eq!(without.dropped_captures.len(), 1);
    let (name, why) = &without.dropped_captures[0];
    assert_eq!(name, "normals");
    assert!(why.contains("CompileOptions::capture"), "{why}");
}

#[test]
fn captures_that_cannot_be_made_say_why() {
    let rig = Rig::new();
    let mut exec = rig.executor(&rig.options(&["ldr"], &["shadow_map"]), None);
    let refused = |exec: &mut Executor, name: &str, layer: u32| {
        exec.capture_layer(&rig.gpu, name, layer).unwrap_err()
    };
    assert!(refused(&mut exec, "light_grid", 0).contains("buffer"));
    assert!(refused(&mut exec, "hdr", 0).contains("CompileOptions::capture"));
    assert!(refused(&mut exec, "no_such", 0).contains("not in the plan"));
    assert!(refused(&mut exec, "shadow_map", 4).contains("no layer 4"));
    exec.capture_layer(&rig.gpu, "shadow_map", 3).unwrap();
    assert_eq!(exec.captures().collect::<Vec<_>>(), [("shadow_map", 3)]);
    // A refused capture of a captured resource leaves the one registered.
    assert!(refused(&mut exec, "shadow_map", 9).contains("no layer 9"));
    assert_eq!(exec.captures().collect::<Vec<_>>(), [("shadow_map", 3)]);

    // Unknown names and buffers in the compile option are warnings: the graph compiles.
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let name = support::root().join("graphs/under_test.graph.ron");
    let desc =
        parse_graph_text(&name.display().to_string(), GRAPH, &mut sources, &mut diags).unwrap();
    let options = rig.options(&[], &["no_such", "light_grid", "normals"]);
    let plan = compile(&desc, &options, &mut diags).unwrap_or_else(|| panic!("{diags:#?}"));
    let warnings: Vec<&str> = diags
        .items
        .iter()
        .filter(|d| d.code == "capture")
        .map(|d| d.message.as_str())
        .collect();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    let normals = plan
        .resources
        .iter()
        .find(|r| &*r.name == "normals")
        .unwrap();
    assert!(
        normals.usages.names().contains(&"COPY_SRC"),
        "{:?}",
        normals.usages.names()
    );
}

/// Slice `z` of mip 0 of a 3D texture whose rows are whole multiples of 256 bytes.
fn read_slice(gpu: &Gpu, texture: &wgpu::Texture, z: u32) -> Vec<u8> {
    let row = texture.width() * texture.format().block_copy_size(None).unwrap();
    assert_eq!(row % wgpu::COPY_BYTES_PER_ROW_ALIGNMENT, 0);
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("slice readback"),
        size: u64::from(row * texture.height()),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d { x: 0, y: 0, z },
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row),
                rows_per_image: Some(texture.height()),
            },
        },
        wgpu::Extent3d {
            width: texture.width(),
            height: texture.height(),
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([encoder.finish()]);
    buffer.map_async(wgpu::MapMode::Read, .., |r| r.unwrap());
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .unwrap();
    let bytes = buffer.get_mapped_range(..).unwrap().to_vec();
    buffer.unmap();
    bytes
}

#[test]
fn a_slice_of_a_3d_texture_is_captured() {
    // Fog keeps forward_plus's froxel passes: their volumes are 3D textures.
    let scene = support::scene_from_text(
        "capture",
        "fog.scene.ron",
        r#"Scene(
    materials: {"grey": Material(base_color: (0.5, 0.5, 0.5, 1.0))},
    entities: [
        Entity(name: "ground", mesh: Plane(size: (600.0, 600.0)), material: "grey"),
        Entity(name: "camera", translation: (0.0, 1.6, 0.0), look_at: (0.0, 1.2, -10.0),
               camera: Perspective(fov_y_degrees: 60.0, near: 0.1)),
        Entity(name: "bulb", translation: (0.5, 1.2, -6.0),
               light: Point(color: (1.0, 0.8, 0.6), intensity: 3000.0, range: 15.0)),
    ],
    fog: Fog(density: 0.05, height_falloff: 0.1, base_height: 0.0),
)"#,
    );
    let rig = Rig::on(scene);
    let graph = support::shipped_graph("forward_plus.graph.ron");
    let mut exec = rig.executor_of(&graph, &rig.options(&["ldr"], &["froxel_light"]), None);
    let slices = 64;
    let volume = exec.texture("froxel_light").unwrap();
    assert_eq!(
        (volume.dimension(), volume.depth_or_array_layers()),
        (wgpu::TextureDimension::D3, slices)
    );
    exec.capture_layer(&rig.gpu, "froxel_light", 20).unwrap();
    rig.render(&mut exec);
    let copy = exec.captured_texture("froxel_light").unwrap();
    assert_eq!(
        (copy.dimension(), copy.depth_or_array_layers()),
        (wgpu::TextureDimension::D3, 1)
    );
    let mut reading = rig.executor_of(&graph, &rig.options(&["ldr", "froxel_light"], &[]), None);
    rig.render(&mut reading);
    let volume = reading.texture("froxel_light").unwrap();
    let slice_20 = read_slice(&rig.gpu, volume, 20);
    let distinct: std::collections::HashSet<&[u8]> = slice_20.chunks_exact(8).collect();
    assert!(
        distinct.len() > 20,
        "the slice varies: {} values",
        distinct.len()
    );
    let captured = read_slice(&rig.gpu, copy, 0);
    assert_eq!(differing(&captured, &slice_20, 8), 0);
    // Known-bad: a neighbouring slice differs.
    let slice_21 = read_slice(&rig.gpu, volume, 21);
    let wrong = differing(&captured, &slice_21, 8);
    assert!(wrong > 1000, "only {wrong} texels differ from slice 21");
}
