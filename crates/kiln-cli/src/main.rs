//! `kiln`: validate and compile render graphs, and inspect scenes, with no GPU.
//!
//! Exit codes: 0 valid (warnings allowed unless `--deny-warnings`), 1 errors in the input,
//! 2 usage or I/O errors. For scenes, as for graphs: the named file missing or unreadable is
//! 2; an error in it, or in a file it refers to (a model, a texture), is 1.

mod bench;
mod budget;
mod compare;
mod diff;
mod render;
mod tune;

use clap::{Parser, Subcommand, ValueEnum};
use kiln_graph::compile::{StageTimes, compile_timed};
use kiln_graph::report::{DiagnosticFormat, plan_to_dot, plan_to_text, render_diagnostics};
use kiln_graph::{
    CompileOptions, Diagnostics, FsLoader, LimitsProfile, LoadOptions, SceneFeatures,
    ScheduleStrategy, Sources, load_graph_with, validate_for_all_scenes,
};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "kiln",
    version,
    about = "Kiln render graphs: validate, compile; scenes: inspect"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check graph files (or every *.graph.ron under directories) for every combination of scene features.
    Validate {
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        #[command(flatten)]
        common: Common,
        /// Diagnostics format.
        #[arg(long, value_enum, default_value = "human")]
        format: DiagFormatArg,
    },
    /// Compile one graph into a plan and print it.
    Compile {
        graph: PathBuf,
        #[command(flatten)]
        common: Common,
        /// Plan format.
        #[arg(long, value_enum, default_value = "text")]
        format: PlanFormat,
        /// Diagnostics format (written to stderr).
        #[arg(long, value_enum, default_value = "human")]
        diagnostics: DiagFormatArg,
        /// Output resolution, WIDTHxHEIGHT. Repeated, every size is compiled and held to
        /// the budgets; the plan printed is the first size's.
        #[arg(long, default_value = "1920x1080", value_parser = parse_size)]
        size: Vec<(u32, u32)>,
        #[command(flatten)]
        budget: budget::BudgetArgs,
        /// Scene features, comma separated (`local_lights,sun_shadows`), `all` or `none`.
        #[arg(long, default_value = "all", value_parser = parse_features)]
        features: SceneFeatures,
        /// Take the features from this scene (*.scene.ron, .gltf or .glb) instead of
        /// `--features`. A scene that cannot be loaded exits 1, or 2 when the file itself
        /// cannot be read.
        #[arg(long, conflicts_with = "features")]
        scene: Option<PathBuf>,
        /// Pass order: as declared, or reordered to lower peak memory.
        #[arg(long, value_enum, default_value = "declaration")]
        schedule: ScheduleArg,
        /// Print the time each compiler stage took to stderr.
        #[arg(long)]
        timings: bool,
    },
    /// Render a graph on a scene with the GPU: writes the frame and prints per-pass GPU ms.
    ///
    /// Exit codes: 0 rendered, 1 an error in the graph, the scene or a shader, or a pass kind
    /// with no implementation (all of them listed), 2 an unreadable file, no GPU adapter, or
    /// an image that cannot be read back or written.
    Render(render::RenderArgs),
    /// Render several graphs on one scene, camera and size, and compare their GPU ms per
    /// pass, memory and error against a reference (FLIP, PSNR, relMSE).
    ///
    /// Exit codes: 0 compared, 1 an error in a graph, the scene or a shader, or a
    /// `--fail-if` gate tripped, 2 an unreadable file, no GPU adapter, or a report that
    /// cannot be written.
    Compare(compare::CompareArgs),
    /// Sweep pass parameters, resource fields, graph files or scene fields over a grid and
    /// report each point's cost (GPU ms) against its error, with the Pareto front.
    ///
    /// Exit codes: 0 swept, 1 an error in the graph, a swept value or the scene, 2 an
    /// unreadable file, no GPU adapter, or an output that cannot be written.
    Bench(bench::BenchArgs),
    /// Find the cheapest settings of pass parameters within an error budget, and write them
    /// as a variant graph that extends the input.
    ///
    /// Exit codes: 0 tuned, 1 an error in the graph or the scene, or no setting within the
    /// budget, 2 an unreadable file, no GPU adapter, or an output that cannot be written.
    Tune(tune::TuneArgs),
    /// Compile two graphs at one size with the same features and compare the plans: passes
    /// added, removed, culled, moved and changed; resources and their bytes; transitions;
    /// dependency edges; the memory figures with their deltas.
    ///
    /// Exit codes: 0 the plans are equal, 1 they differ, or a graph has errors (its
    /// diagnostics are printed and nothing is compared), 2 a usage or I/O error.
    Diff(diff::DiffArgs),
    /// Load a scene (*.scene.ron, .gltf or .glb) and print what it holds: entities, meshes,
    /// vertices, triangles, materials, textures, lights, cameras, the world bounding box, the
    /// scene features and the warnings.
    ///
    /// Exit codes: 0 loaded (warnings allowed), 1 an error in the scene or in a file it refers
    /// to (a model, texture or buffer that is missing or malformed), 2 the named file itself is
    /// missing or unreadable, or a bad option. Errors name the file, with line and column for
    /// scene files.
    Scene {
        /// A *.scene.ron, .gltf or .glb file.
        file: PathBuf,
        /// Summary format.
        #[arg(long, value_enum, default_value = "text")]
        format: SummaryFormat,
    },
}

#[derive(clap::Args)]
struct Common {
    /// The device to check against: every device's defaults, the downlevel ones, or this
    /// machine's GPU (`adapter`: its limits, features and format table).
    #[arg(long, value_enum, default_value = "default")]
    limits: LimitsArg,
    /// Fail on warnings too.
    #[arg(long)]
    deny_warnings: bool,
    /// The folder every `extends` must resolve inside (symlinks resolved). Default: the
    /// graph's project, the nearest folder above it with `graphs/` or `shaders/`, else the
    /// graph's own folder.
    #[arg(long)]
    root: Option<PathBuf>,
    /// Where generic passes' shaders are; every shader and import is read inside it.
    /// Default: `shaders/` in the root.
    #[arg(long)]
    shaders: Option<PathBuf>,
    /// The largest graph file read (the named one and every base), in bytes.
    #[arg(long, default_value_t = kiln_graph::contained_read::DEFAULT_MAX_GRAPH_BYTES)]
    max_graph_bytes: u64,
    /// The largest shader file read, in bytes.
    #[arg(long, default_value_t = kiln_graph::contained_read::DEFAULT_MAX_SHADER_BYTES)]
    max_shader_bytes: u64,
}

impl Common {
    fn load_options(&self) -> LoadOptions {
        LoadOptions {
            root: self.root.clone(),
            max_graph_bytes: self.max_graph_bytes,
        }
    }

    /// The shader folder for a graph: `--shaders`, or `shaders/` in the graph's root.
    fn shader_folder(&self, graph: &Path) -> PathBuf {
        match (&self.shaders, &self.root) {
            (Some(s), _) => s.clone(),
            (None, Some(root)) => root.join("shaders"),
            (None, None) => kiln_graph::contained_read::project_root(graph).join("shaders"),
        }
    }

    fn shader_library(&self, folder: PathBuf) -> kiln_shader::ShaderLibrary {
        kiln_shader::ShaderLibrary::with_files(
            kiln_shader::FsShaderFiles::new(folder).with_max_bytes(self.max_shader_bytes),
        )
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum DiagFormatArg {
    Human,
    Json,
    Github,
}

#[derive(Clone, Copy, ValueEnum)]
enum PlanFormat {
    Text,
    Json,
    Dot,
}

#[derive(Clone, Copy, ValueEnum)]
enum SummaryFormat {
    Text,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum LimitsArg {
    Default,
    Downlevel,
    /// The limits, features and format table of the GPU `kiln render` would use here.
    Adapter,
}

#[derive(Clone, Copy, ValueEnum)]
enum ScheduleArg {
    Declaration,
    MinMemory,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or("expected WIDTHxHEIGHT, e.g. 1920x1080")?;
    let w: u32 = w.trim().parse().map_err(|_| format!("bad width `{w}`"))?;
    let h: u32 = h.trim().parse().map_err(|_| format!("bad height `{h}`"))?;
    if w == 0 || h == 0 || w > 65536 || h > 65536 {
        return Err("width and height must be 1 to 65536".into());
    }
    Ok((w, h))
}

fn parse_features(s: &str) -> Result<SceneFeatures, String> {
    SceneFeatures::parse_list(s)
}

impl From<DiagFormatArg> for DiagnosticFormat {
    fn from(f: DiagFormatArg) -> Self {
        match f {
            DiagFormatArg::Human => DiagnosticFormat::Human,
            DiagFormatArg::Json => DiagnosticFormat::Json,
            DiagFormatArg::Github => DiagnosticFormat::Github,
        }
    }
}

impl LimitsArg {
    /// The profile to compile against; `adapter` opens the GPU to read it.
    fn profile(self) -> Result<LimitsProfile, String> {
        Ok(match self {
            LimitsArg::Default => LimitsProfile::Default,
            LimitsArg::Downlevel => LimitsProfile::Downlevel,
            LimitsArg::Adapter => {
                let gpu = kiln_render::Gpu::headless()
                    .map_err(|e| format!("--limits adapter needs a GPU adapter: {e}"))?;
                LimitsProfile::Adapter(std::sync::Arc::new(gpu.profile()))
            }
        })
    }
}

fn main() -> ExitCode {
    // A dependency that panics on a malformed model is reported as an error about the file;
    // its panic message would only repeat that.
    kiln_scene::guard::silence_caught_panics();
    let cli = Cli::parse();
    match cli.command {
        Command::Validate {
            paths,
            common,
            format,
        } => validate(&paths, &common, format.into()),
        Command::Compile {
            graph,
            common,
            format,
            diagnostics,
            size,
            features,
            scene,
            schedule,
            timings,
            budget,
        } => {
            let features = match scene {
                Some(path) => match kiln_scene::load(&path) {
                    Ok(scene) => scene.features(),
                    Err(e) => return scene_error(&e),
                },
                None => features,
            };
            let limits = match common.limits.profile() {
                Ok(l) => l,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let options = CompileOptions {
                width: size[0].0,
                height: size[0].1,
                features,
                limits,
                schedule: match schedule {
                    ScheduleArg::Declaration => ScheduleStrategy::Declaration,
                    ScheduleArg::MinMemory => ScheduleStrategy::MinMemory,
                },
                read_back: Vec::new(),
                capture: Vec::new(),
            };
            compile_one(
                &graph,
                &options,
                &common,
                format,
                diagnostics.into(),
                timings,
                &budget::CompileBudget {
                    args: &budget,
                    more_sizes: &size[1..],
                },
            )
        }
        Command::Scene { file, format } => scene_summary(&file, format),
        Command::Render(args) => render::render(&args),
        Command::Compare(args) => compare::compare(&args),
        Command::Bench(args) => bench::bench(&args),
        Command::Tune(args) => tune::tune(&args),
        Command::Diff(args) => diff::diff(&args),
    }
}

fn scene_summary(file: &Path, format: SummaryFormat) -> ExitCode {
    let scene = match kiln_scene::load(file) {
        Ok(s) => s,
        Err(e) => return scene_error(&e),
    };
    let summary = kiln_scene::SceneSummary::of(&scene);
    match format {
        SummaryFormat::Text => print!("{}", summary.to_text()),
        SummaryFormat::Json => println!("{}", summary.to_json()),
    }
    ExitCode::SUCCESS
}

/// Prints a scene error; 2 when the named file itself cannot be read, 1 otherwise.
fn scene_error(e: &kiln_scene::SceneError) -> ExitCode {
    eprintln!("error: {e}");
    if e.is_unreadable_input() {
        ExitCode::from(2)
    } else {
        ExitCode::from(1)
    }
}

/// Graph files named directly, plus every `*.graph.ron` under named directories, sorted.
fn collect(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            walk(p, &mut out).map_err(|e| format!("cannot read `{}`: {e}", p.display()))?;
        } else if p.exists() {
            out.push(p.clone());
        } else {
            return Err(format!("`{}` does not exist", p.display()));
        }
    }
    out.sort();
    Ok(out)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            walk(&path, out)?;
        } else if path.to_string_lossy().ends_with(".graph.ron") {
            out.push(path);
        }
    }
    Ok(())
}

fn validate(paths: &[PathBuf], common: &Common, format: DiagnosticFormat) -> ExitCode {
    let files = match collect(paths) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let limits = match common.limits.profile() {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let mut sources = Sources::new();
    let mut all = Diagnostics::default();
    let mut io_error = false;
    // One library per shader folder, so graphs of one project share composed shaders.
    let mut libraries: std::collections::HashMap<PathBuf, kiln_shader::ShaderLibrary> =
        std::collections::HashMap::new();
    let load_options = common.load_options();
    for file in &files {
        let mut diags = Diagnostics::default();
        if let Some(desc) =
            load_graph_with(file, &mut FsLoader, &load_options, &mut sources, &mut diags)
        {
            validate_for_all_scenes(&desc, limits.clone(), &mut diags);
            kiln_graph::compile::budget_scenes::check_graph_budgets(
                &desc,
                limits.clone(),
                &mut diags,
            );
            let folder = common.shader_folder(file);
            let library = libraries
                .entry(folder.clone())
                .or_insert_with(|| common.shader_library(folder));
            kiln_shader::check_graph(&desc, library, &mut sources, &mut diags);
        }
        io_error |= diags.items.iter().any(|d| d.code == "io");
        diags.sort();
        // A file that several graphs extend is checked with each of them: report each of
        // its problems once.
        let place = |d: &kiln_graph::Diagnostic| {
            let span = d
                .span
                .map(|s| (sources.get(s.file).name.clone(), s.start, s.end));
            (d.severity, d.code, d.message.clone(), span)
        };
        let seen: std::collections::HashSet<_> = all.items.iter().map(place).collect();
        diags.items.retain(|d| !seen.contains(&place(d)));
        all.extend(diags);
    }
    print_diagnostics(&all, &sources, format, true);
    if format == DiagnosticFormat::Human {
        eprintln!(
            "validated {} graph file(s): {} error(s), {} warning(s)",
            files.len(),
            all.error_count(),
            all.warning_count()
        );
    }
    exit_code(&all, common.deny_warnings, io_error)
}

fn compile_one(
    graph: &Path,
    options: &CompileOptions,
    common: &Common,
    format: PlanFormat,
    diag_format: DiagnosticFormat,
    timings: bool,
    budget: &budget::CompileBudget,
) -> ExitCode {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let mut times = StageTimes::default();
    let parse_start = std::time::Instant::now();
    let desc = load_graph_with(
        graph,
        &mut FsLoader,
        &common.load_options(),
        &mut sources,
        &mut diags,
    );
    times.0.push(("read+parse", parse_start.elapsed()));
    let plan = desc.as_ref().and_then(|d| {
        // The same shader path checks as `validate`, so no plan names a file it refuses.
        let mut library = common.shader_library(common.shader_folder(graph));
        kiln_shader::check_shader_paths(d, &mut library, &mut sources, &mut diags);
        compile_timed(d, options, &mut diags, &mut times)
    });
    if let (Some(d), Some(p)) = (&desc, &plan) {
        budget.check(d, p, options, &mut diags);
    }
    if timings {
        for (stage, t) in &times.0 {
            eprintln!("{stage:>14} {:>10.1} µs", t.as_secs_f64() * 1e6);
        }
        eprintln!(
            "{:>14} {:>10.1} µs",
            "total",
            times.0.iter().map(|(_, t)| t.as_secs_f64()).sum::<f64>() * 1e6
        );
    }
    diags.sort();
    // The plan owns stdout here, so diagnostics of every format go to stderr.
    print_diagnostics(&diags, &sources, diag_format, false);
    let io_error = diags.items.iter().any(|d| d.code == "io");
    let code = exit_code(&diags, common.deny_warnings, io_error);
    if let Some(plan) = plan
        && code == ExitCode::SUCCESS
    {
        let text = match format {
            PlanFormat::Text => plan_to_text(&plan),
            PlanFormat::Json => plan.to_json() + "\n",
            PlanFormat::Dot => plan_to_dot(&plan),
        };
        print!("{text}");
    }
    code
}

/// Machine-readable forms go to stdout when nothing else is printed there, so scripts can
/// read them alone; human text always goes to stderr.
fn print_diagnostics(
    diags: &Diagnostics,
    sources: &Sources,
    format: DiagnosticFormat,
    stdout_free: bool,
) {
    let text = render_diagnostics(&diags.items, sources, format);
    if stdout_free && format != DiagnosticFormat::Human {
        print!("{text}");
    } else {
        eprint!("{text}");
    }
}

fn exit_code(diags: &Diagnostics, deny_warnings: bool, io_error: bool) -> ExitCode {
    if io_error {
        ExitCode::from(2)
    } else if diags.has_errors() || (deny_warnings && diags.warning_count() > 0) {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
