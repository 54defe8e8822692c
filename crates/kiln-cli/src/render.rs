//! `kiln render`: compile a graph for a scene, run it on the GPU, write the frame as a PNG and
//! print each pass's GPU time.

use kiln_graph::report::{DiagnosticFormat, render_diagnostics};
use kiln_graph::{CompileOptions, Diagnostics, FsLoader, Sources, compile, load_graph};
use kiln_render::generic::GenericShaders;
use kiln_render::light_grid::{light_grid_writers, read_light_grid};
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use kiln_shader::ShaderLibrary;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct RenderArgs {
    /// The *.graph.ron to render.
    pub graph: PathBuf,
    /// A *.scene.ron, .gltf or .glb file.
    pub scene: PathBuf,
    /// The PNG to write.
    #[arg(short, long, default_value = "frame.png")]
    pub output: PathBuf,
    /// Output resolution, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = crate::parse_size)]
    pub size: (u32, u32),
    /// Frames to render; the times printed are each pass's median over the frames after the
    /// first (which also compiles pipelines), or the first frame's when there is one.
    #[arg(long, default_value = "1")]
    pub frames: u32,
    /// Also write this resource as `<output>.<NAME>.png`; `NAME.exr` writes
    /// `<output>.<NAME>.exr` with linear float values at full precision (repeatable).
    #[arg(long)]
    pub dump: Vec<String>,
    /// Where generic passes' shaders are.
    #[arg(long, default_value = "shaders")]
    pub shaders: PathBuf,
    /// The moment of the scene's animations to render, in seconds (the first frame's).
    #[arg(long, default_value = "0", value_parser = parse_seconds)]
    pub time: f32,
    /// Frames per second of `--frames`: frame k shows the moment `time + k / fps`.
    #[arg(long, default_value = "60", value_parser = parse_fps)]
    pub fps: f32,
}

fn parse_seconds(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(t) if t.is_finite() => Ok(t),
        _ => Err(format!("`{s}` is not a finite number of seconds")),
    }
}

fn parse_fps(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(f) if f.is_finite() && f > 0.0 => Ok(f),
        _ => Err(format!("`{s}` is not a positive frame rate")),
    }
}

fn fail(code: u8, message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(code)
}

pub fn render(args: &RenderArgs) -> ExitCode {
    let mut scene = match kiln_scene::load(&args.scene) {
        Ok(s) => s,
        Err(e) => return fail(if e.is_unreadable_input() { 2 } else { 1 }, e),
    };
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let Some(desc) = load_graph(&args.graph, &mut FsLoader, &mut sources, &mut diags) else {
        eprint!(
            "{}",
            render_diagnostics(&diags.items, &sources, DiagnosticFormat::Human)
        );
        return ExitCode::from(if diags.items.iter().any(|d| d.code == "io") {
            2
        } else {
            1
        });
    };
    let options = CompileOptions {
        width: args.size.0,
        height: args.size.1,
        features: scene.features(),
        read_back: args
            .dump
            .iter()
            .map(|d| dump_request(d).0.to_string())
            .collect(),
        ..CompileOptions::default()
    };
    let mut plan = compile(&desc, &options, &mut diags);
    // Light grids are read back after the frame, to report tiles that overflowed.
    if let Some(p) = &plan {
        let grids: Vec<String> = light_grid_writers(p)
            .into_iter()
            .map(|(_, grid)| grid)
            .filter(|g| !options.read_back.contains(g))
            .collect();
        if !grids.is_empty() {
            let mut with_grids = options.clone();
            with_grids.read_back.extend(grids);
            plan = compile(&desc, &with_grids, &mut Diagnostics::default());
        }
    }
    let mut library = ShaderLibrary::new(&args.shaders);
    let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    diags.sort();
    let errors: Vec<_> = diags
        .items
        .iter()
        .filter(|d| d.is_error())
        .cloned()
        .collect();
    if !errors.is_empty() {
        eprint!(
            "{}",
            render_diagnostics(&errors, &sources, DiagnosticFormat::Human)
        );
        return ExitCode::from(1);
    }
    let plan = plan.expect("no errors");
    let gpu = match Gpu::headless() {
        Ok(g) => g,
        Err(e) => return fail(2, e),
    };
    eprintln!("adapter: {}", gpu.describe());
    if let Err(e) = scene.apply_animation(args.time) {
        return fail(1, e);
    }
    let mut gpu_scene = GpuScene::new(&gpu, &scene);
    for why in gpu_scene.unposed() {
        eprintln!("warning: {why}");
    }
    let inputs = ExecutorInputs {
        scene: Some(&gpu_scene),
        shaders,
    };
    let mut exec = match Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None) {
        Ok(e) => e,
        Err(e) => return fail(1, e),
    };
    if let Some(why) = exec.posing_fallback(Some(&gpu_scene)) {
        eprintln!("warning: {why}");
    }
    let mut view = FrameView::of_scene(&gpu_scene, exec.plan.width, exec.plan.height);
    let mut frames = Vec::new();
    for frame in 0..args.frames.max(1) {
        if frame > 0 {
            view.advance(1.0 / args.fps);
            let time = args.time + frame as f32 / args.fps;
            if let Err(e) =
                kiln_render::scene_gpu::pose::pose(&gpu, &mut scene, &mut gpu_scene, time)
            {
                return fail(1, e);
            }
            // An animated camera moves the view with it.
            view.world_from_view = gpu_scene.camera.world_from_view;
        }
        match exec.render(&gpu, Some(&gpu_scene), &view) {
            Ok(t) => frames.push(t),
            Err(e) => return fail(1, e),
        };
    }
    // The first frame also pays for compiling pipelines; later ones are the steady state.
    let steady = if frames.len() > 1 {
        &frames[1..]
    } else {
        &frames[..]
    };
    let times = kiln_render::FrameTimes::median(steady);
    if times.passes.is_empty() {
        println!("(this adapter has no timestamp queries: no per-pass times)");
    }
    for (pass, ms) in &times.passes {
        println!("{pass:<24} {ms:>8.3} ms");
    }
    println!("{:<24} {:>8.3} ms", "total", times.total_ms());
    for (pass, grid) in light_grid_writers(&exec.plan) {
        match read_light_grid(&gpu, &exec, &grid) {
            Ok(g) => {
                let o = g.overflow();
                println!(
                    "{}: {} of {} tiles overflowed ({} light-tile pairs dropped); the fullest is touched by {} lights",
                    pass.name,
                    o.tiles,
                    g.tile_count(),
                    o.dropped,
                    o.worst
                );
            }
            Err(e) => return fail(2, e),
        }
    }
    let output = desc.output.value.clone();
    if let Err(e) = save_png(&gpu, &exec, &output, &args.output) {
        return fail(2, e);
    }
    for request in &args.dump {
        let (name, format) = dump_request(request);
        let path = dump_path(&args.output, name, format);
        let saved = match format {
            DumpFormat::Png => save_png(&gpu, &exec, name, &path),
            DumpFormat::Exr => save_exr(&gpu, &exec, name, &path),
        };
        if let Err(e) = saved {
            return fail(2, e);
        }
        println!("dumped `{name}` to {}", path.display());
    }
    ExitCode::SUCCESS
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum DumpFormat {
    Png,
    Exr,
}

/// `NAME`, `NAME.png` or `NAME.exr`.
fn dump_request(request: &str) -> (&str, DumpFormat) {
    if let Some(name) = request.strip_suffix(".exr") {
        (name, DumpFormat::Exr)
    } else {
        (
            request.strip_suffix(".png").unwrap_or(request),
            DumpFormat::Png,
        )
    }
}

fn dump_path(output: &Path, name: &str, format: DumpFormat) -> PathBuf {
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "frame".into());
    let extension = match format {
        DumpFormat::Png => "png",
        DumpFormat::Exr => "exr",
    };
    output.with_file_name(format!("{stem}.{name}.{extension}"))
}

fn texture<'e>(exec: &'e Executor, name: &str) -> Result<&'e kiln_render::wgpu::Texture, String> {
    exec.texture(name).ok_or_else(|| {
        let names: Vec<&str> = exec
            .plan
            .resources
            .iter()
            .filter(|r| exec.texture(&r.name).is_some())
            .map(|r| &*r.name)
            .collect();
        format!(
            "`{name}` is not a texture of this plan; its textures are: {}",
            names.join(", ")
        )
    })
}

fn save_exr(gpu: &Gpu, exec: &Executor, name: &str, path: &Path) -> Result<(), String> {
    let image = read_texture(gpu, texture(exec, name)?).map_err(|e| e.to_string())?;
    let rgba = image.to_rgba_f32().map_err(|e| e.to_string())?;
    let buffer = image::Rgba32FImage::from_raw(image.width, image.height, rgba)
        .ok_or("the texture's size and its texels disagree")?;
    image::DynamicImage::ImageRgba32F(buffer)
        .save_with_format(path, image::ImageFormat::OpenExr)
        .map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

/// A light grid as a heat map: each pixel its tile's count of listed lights, scaled to the
/// most any tile lists; white where a tile overflowed.
fn save_light_grid_png(gpu: &Gpu, exec: &Executor, name: &str, path: &Path) -> Result<(), String> {
    let grid = read_light_grid(gpu, exec, name)?;
    let most = (0..grid.tile_count())
        .map(|t| grid.listed(t).len() as u32)
        .max()
        .unwrap_or(0);
    let (width, height) = (exec.plan.width, exec.plan.height);
    println!("`{name}`: black is no light, red is {most} lights per tile, white an overflow");
    image::save_buffer(
        path,
        &grid.heat_map(width, height, most),
        width,
        height,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

fn save_png(gpu: &Gpu, exec: &Executor, name: &str, path: &Path) -> Result<(), String> {
    if light_grid_writers(&exec.plan)
        .iter()
        .any(|(_, g)| g == name)
    {
        return save_light_grid_png(gpu, exec, name, path);
    }
    let image = read_texture(gpu, texture(exec, name)?).map_err(|e| e.to_string())?;
    let rgba = image.to_rgba8().map_err(|e| e.to_string())?;
    image::save_buffer(
        path,
        &rgba,
        image.width,
        image.height,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}
