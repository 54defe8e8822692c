//! A graph rendered for comparison: its output frame, its linear HDR frame, each pass's GPU
//! time over the frames after the first, and its memory. Every graph of one comparison is
//! rendered on one device, one uploaded scene, one camera and one size.

use crate::metrics::{HdrFrame, Rgba8Frame};
use crate::timing::{Spread, TimeSummary};
use kiln_graph::report::{DiagnosticFormat, render_diagnostics};
use kiln_graph::{CompileOptions, Diagnostics, FsLoader, GraphLoader, Plan, Sources, compile};
use kiln_render::generic::GenericShaders;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameTimes, FrameView, Gpu, Registry, kinds};
use kiln_shader::ShaderLibrary;
use std::path::{Path, PathBuf};

/// Why a graph could not be compared, with the exit code `kiln` gives it.
#[derive(Debug)]
pub enum Failure {
    /// An error in a graph, the scene or a shader (exit 1).
    Input(String),
    /// An unreadable file, no GPU adapter, a frame that cannot be read back (exit 2).
    Environment(String),
}

impl Failure {
    pub fn exit_code(&self) -> u8 {
        match self {
            Failure::Input(_) => 1,
            Failure::Environment(_) => 2,
        }
    }

    pub fn message(&self) -> &str {
        match self {
            Failure::Input(m) | Failure::Environment(m) => m,
        }
    }
}

/// How every graph of a comparison is rendered.
#[derive(Clone, Debug)]
pub struct RenderSettings {
    pub size: (u32, u32),
    /// Frames rendered; the first also compiles pipelines and is not timed unless it is
    /// the only one.
    pub frames: u32,
    /// Where generic passes' shaders are.
    pub shaders: PathBuf,
    /// The linear HDR resource relMSE is measured on; by default the float texture the
    /// output's writer reads.
    pub hdr: Option<String>,
}

pub struct RenderedGraph {
    pub path: PathBuf,
    /// The graph's `name`.
    pub name: String,
    pub frame: Rgba8Frame,
    /// The HDR resource's name and values, when the plan has one.
    pub hdr: Option<(String, HdrFrame)>,
    pub times: TimeSummary,
    pub plan: Plan,
}

/// The errors among `diags` as the human format prints them, and whether one is an I/O
/// error (the environment's fault, not the graph's).
pub(crate) fn error_report(diags: &Diagnostics, sources: &Sources) -> (String, bool) {
    let errors: Vec<_> = diags
        .items
        .iter()
        .filter(|d| d.is_error())
        .cloned()
        .collect();
    let io = errors.iter().any(|d| d.code == "io");
    (
        render_diagnostics(&errors, sources, DiagnosticFormat::Human),
        io,
    )
}

/// The device and the scene every graph of a comparison renders on.
pub struct Stage {
    pub gpu: Gpu,
    pub scene: kiln_scene::Scene,
    pub gpu_scene: GpuScene,
    registry: Registry,
}

impl Stage {
    pub fn open(scene: &Path) -> Result<Stage, Failure> {
        let loaded = kiln_scene::load(scene).map_err(|e| {
            if e.is_unreadable_input() {
                Failure::Environment(e.to_string())
            } else {
                Failure::Input(e.to_string())
            }
        })?;
        let gpu = Gpu::headless().map_err(|e| Failure::Environment(e.to_string()))?;
        let gpu_scene = GpuScene::new(&gpu, &loaded);
        Ok(Stage {
            gpu,
            scene: loaded,
            gpu_scene,
            registry: kinds::builtin(),
        })
    }

    /// Replace the scene every later render draws: how a sweep of a scene field renders
    /// each point on the scene built with that point's value.
    pub fn set_scene(&mut self, scene: kiln_scene::Scene) {
        self.gpu_scene = GpuScene::new(&self.gpu, &scene);
        self.scene = scene;
    }

    /// The plan of the graph at `path` at the settings' size for the stage's scene,
    /// compiled but not rendered.
    pub fn plan(&self, path: &Path, settings: &RenderSettings) -> Result<Plan, Failure> {
        let mut sources = Sources::new();
        let mut diags = Diagnostics::default();
        let desc = kiln_graph::load_graph(path, &mut FsLoader, &mut sources, &mut diags);
        let options = CompileOptions {
            width: settings.size.0,
            height: settings.size.1,
            features: self.scene.features(),
            ..CompileOptions::default()
        };
        desc.and_then(|d| compile(&d, &options, &mut diags))
            .filter(|_| !diags.has_errors())
            .ok_or_else(|| Failure::Input(error_report(&diags, &sources).0))
    }

    /// Render the graph at `path` (read from disk).
    pub fn render(&self, path: &Path, settings: &RenderSettings) -> Result<RenderedGraph, Failure> {
        self.render_with(path, &mut FsLoader, settings)
    }

    /// Render the graph at `path`, its text (and its bases') read through `loader`: how a
    /// sweep renders a graph with patched parameters without writing it to disk.
    pub fn render_with(
        &self,
        path: &Path,
        loader: &mut dyn GraphLoader,
        settings: &RenderSettings,
    ) -> Result<RenderedGraph, Failure> {
        let mut sources = Sources::new();
        let mut diags = Diagnostics::default();
        let report = |diags: &Diagnostics, sources: &Sources| match error_report(diags, sources) {
            (text, true) => Failure::Environment(text),
            (text, false) => Failure::Input(text),
        };
        let Some(desc) = kiln_graph::load_graph(path, loader, &mut sources, &mut diags) else {
            return Err(report(&diags, &sources));
        };
        let output = desc.output.value.to_string();
        let options = CompileOptions {
            width: settings.size.0,
            height: settings.size.1,
            features: self.scene.features(),
            ..CompileOptions::default()
        };
        let first = compile(&desc, &options, &mut diags);
        let hdr = match (&settings.hdr, &first) {
            (Some(name), _) => Some(name.clone()),
            (None, Some(plan)) => hdr_of(plan, &output),
            (None, None) => None,
        };
        let mut library = ShaderLibrary::new(&settings.shaders);
        let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
        if diags.has_errors() {
            return Err(report(&diags, &sources));
        }
        // Compiled again with the HDR resource kept for reading back after the frame.
        let options = CompileOptions {
            read_back: hdr.iter().cloned().collect(),
            ..options
        };
        let plan = compile(&desc, &options, &mut diags).ok_or_else(|| report(&diags, &sources))?;
        let inputs = ExecutorInputs {
            scene: Some(&self.gpu_scene),
            shaders,
        };
        let mut executor = Executor::new(&self.gpu, plan, &self.registry, &inputs, None)
            .map_err(|e| Failure::Input(e.to_string()))?;
        let view = FrameView::of_scene(&self.gpu_scene, settings.size.0, settings.size.1);
        let mut frames: Vec<FrameTimes> = Vec::new();
        let mut walls: Vec<f64> = Vec::new();
        for _ in 0..settings.frames.max(1) {
            // The same view every frame: the frames compared show one moment. `render`
            // returns once the GPU has finished the frame (it reads the timestamps back, or
            // waits), so its wall time holds all of the frame's work.
            let start = std::time::Instant::now();
            let times = executor
                .render(&self.gpu, Some(&self.gpu_scene), &view)
                .map_err(|e| Failure::Input(e.to_string()))?;
            walls.push(start.elapsed().as_secs_f64() * 1e3);
            frames.push(times);
        }
        let first_steady = usize::from(frames.len() > 1);
        let steady = &frames[first_steady..];
        let frame = self.read_rgba8(&executor, &output)?;
        let hdr = match hdr {
            Some(name) => Some((name.clone(), self.read_hdr(&executor, &name)?)),
            None => None,
        };
        Ok(RenderedGraph {
            path: path.to_path_buf(),
            name: desc.name.value.to_string(),
            frame,
            hdr,
            times: TimeSummary {
                wall: Spread::of(&walls[first_steady..]),
                ..TimeSummary::of(steady)
            },
            plan: executor.plan.clone(),
        })
    }

    fn texture<'e>(
        executor: &'e Executor,
        name: &str,
    ) -> Result<&'e kiln_render::wgpu::Texture, Failure> {
        executor
            .texture(name)
            .ok_or_else(|| Failure::Input(format!("`{name}` is not a texture of the plan")))
    }

    fn read_rgba8(&self, executor: &Executor, name: &str) -> Result<Rgba8Frame, Failure> {
        let image = read_texture(&self.gpu, Self::texture(executor, name)?)
            .map_err(|e| Failure::Environment(e.to_string()))?;
        let rgba = image
            .to_rgba8()
            .map_err(|e| Failure::Environment(e.to_string()))?;
        Ok(Rgba8Frame {
            width: image.width,
            height: image.height,
            rgba,
        })
    }

    fn read_hdr(&self, executor: &Executor, name: &str) -> Result<HdrFrame, Failure> {
        let image = read_texture(&self.gpu, Self::texture(executor, name)?)
            .map_err(|e| Failure::Environment(e.to_string()))?;
        let rgba = image
            .to_rgba_f32()
            .map_err(|e| Failure::Environment(e.to_string()))?;
        Ok(HdrFrame {
            width: image.width,
            height: image.height,
            rgb: rgba
                .chunks_exact(4)
                .flat_map(|p| [p[0], p[1], p[2]])
                .collect(),
        })
    }
}

/// The linear HDR frame of a plan: the float texture of the output's size that the pass
/// writing the output reads (`hdr_final` before tonemapping, in the shipped graphs).
pub fn hdr_of(plan: &Plan, output: &str) -> Option<String> {
    let writer = plan.passes.iter().rev().find(|p| {
        p.accesses
            .iter()
            .any(|a| &*a.resource == output && a.access.writes())
    })?;
    writer.accesses.iter().find_map(|a| {
        let resource = plan.resources.iter().find(|r| r.name == a.resource)?;
        let kiln_graph::plan::ResourceShape::Texture {
            format,
            width,
            height,
            ..
        } = resource.desc
        else {
            return None;
        };
        let float = matches!(
            format,
            wgpu_types::TextureFormat::Rgba16Float | wgpu_types::TextureFormat::Rgba32Float
        );
        (!a.access.writes() && float && (width, height) == (plan.width, plan.height))
            .then(|| a.resource.to_string())
    })
}
