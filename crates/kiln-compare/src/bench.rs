//! `kiln bench`'s sweep: every point of a grid of pass parameters, resource fields, graph
//! files or scene fields rendered as a variant of the graph (on the scene built with the
//! point's scene fields), its cost and its error against the reference (`--reference`, else
//! the sweep's highest setting), and the Pareto front of cost against error. The cost is the
//! GPU ms per frame of the passes the sweep changes, or on request the wall ms of the whole
//! frame, or, for a sweep of scene fields, the wall ms of the part of the scene's build that
//! they change (`Cost`).

use crate::changes::differing_passes;
use crate::graph_axis;
use crate::rendered::{Failure, RenderSettings, RenderedGraph, Stage};
use crate::report::ErrorReport;
use crate::scene_axis;
use crate::sweep::{Sweep, grid, highest, pareto_front, settings_at};
use crate::timing::{Spread, TimeSummary};
use crate::variant::{
    OverlayLoader, Setting, Target, describe, resource_declarations, variant_path, variant_text,
};
use serde::Serialize;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Serialize)]
pub struct PointResult {
    /// The value on each axis.
    pub values: Vec<String>,
    pub settings: Vec<Setting>,
    /// The point's cost in ms, as the report's `cost` says. `None` on an adapter with no
    /// timestamps.
    pub ms: Option<f64>,
    /// For a sweep of scene fields: the prefilter's GPU ms from its timestamps, beside the
    /// wall time the cost is (on lavapipe they do not follow the work).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prefilter_timestamp_ms: Option<f64>,
    /// The whole frame's GPU ms, median with quartiles.
    pub total_ms: Option<Spread>,
    pub flip_mean: f64,
    pub rel_mse: Option<f64>,
    pub psnr_db: Option<f64>,
    pub pareto: bool,
}

/// What a sweep's cost (`PointResult::ms`) measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Cost {
    /// The GPU ms per frame of the passes the sweep changes, the sum of their medians:
    /// those whose parameters are swept, those that use a swept resource, and, on a graph
    /// axis, those its graphs do not all run alike (`changes::differing_passes`).
    SweptPasses,
    /// The wall ms, once per scene build, of the environment map's specular prefilter,
    /// from the call to the GPU finishing, median of three runs
    /// (`scene_axis::prefilter_wall_ms`): what the scene fields of the environment cost.
    Prefilter,
    /// The wall ms per frame, from the render call to the GPU finishing it, median of the
    /// frames after the first: the whole frame, for adapters whose timestamps miss work
    /// (lavapipe's compute passes read fractions of a millisecond for seconds of work).
    /// The other passes are the same at every point, so the differences are the sweep's.
    FrameWall,
}

impl Cost {
    /// The CSV column.
    pub fn column(self) -> &'static str {
        match self {
            Cost::SweptPasses => "swept_ms",
            Cost::Prefilter => "prefilter_build_ms",
            Cost::FrameWall => "frame_wall_ms",
        }
    }

    /// An axis label.
    pub fn describe(self) -> &'static str {
        match self {
            Cost::SweptPasses => "GPU ms per frame of the swept passes",
            Cost::Prefilter => "wall ms of the IBL prefilter on the GPU, once per scene build",
            Cost::FrameWall => "wall ms per frame, render call to GPU done",
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct SweepReport {
    pub graph: String,
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub frames: u32,
    pub adapter: String,
    /// What errors are measured against.
    pub reference: String,
    /// Each swept axis's name (`gtao.slices`, `shadows.cascades+@shadow_map.layers`,
    /// `graph`, `scene:environment.prefilter_samples`).
    pub axes: Vec<String>,
    /// What each point's `ms` measures.
    pub cost: Cost,
    /// The passes whose GPU ms make the cost, when it is `SweptPasses`.
    pub costed_passes: Vec<String>,
    pub points: Vec<PointResult>,
}

/// The graph a point extends: its value on the graph axis, else the input.
fn base_of<'a>(graph: &'a Path, settings: &'a [Setting]) -> &'a Path {
    settings
        .iter()
        .find(|s| s.target == Target::Graph)
        .map_or(graph, |s| Path::new(&s.value))
}

/// Render `graph` with `settings` applied, as the variant a sweep reads from memory: beside
/// the point's graph (its value on a graph axis, else `graph`), extending it by file name.
/// Scene fields are not applied here (`run_sweep` builds the point's scene).
pub fn render_point(
    stage: &Stage,
    graph: &Path,
    settings: &[Setting],
    render: &RenderSettings,
) -> Result<RenderedGraph, Failure> {
    let base = base_of(graph, settings);
    let path = variant_path(base, "sweep");
    let base_name = base
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let resources = resource_declarations(base, settings).map_err(Failure::Input)?;
    let text = variant_text(
        &base_name,
        &describe(settings),
        "a sweep point",
        settings,
        &resources,
    );
    stage.render_with(&path, &mut OverlayLoader::new(path.clone(), text), render)
}

/// The passes whose time a point costs: those whose parameters are swept, and those that
/// use a swept resource.
pub fn costed_passes(sweeps: &[Sweep], plan: &kiln_graph::Plan) -> Vec<String> {
    let mut passes: Vec<String> = Vec::new();
    for t in sweeps.iter().flat_map(|s| &s.targets) {
        match t {
            Target::Param { pass, .. } => passes.push(pass.clone()),
            Target::Resource { resource, .. } => passes.extend(
                plan.passes
                    .iter()
                    .filter(|p| p.accesses.iter().any(|a| &*a.resource == resource))
                    .map(|p| p.name.to_string()),
            ),
            Target::Graph | Target::Scene { .. } => {}
        }
    }
    passes.sort();
    passes.dedup();
    passes
}

/// The GPU ms of `passes` in a rendered point: the sum of their medians.
pub fn cost_ms(rendered: &RenderedGraph, passes: &[String]) -> Option<f64> {
    pass_ms(&rendered.times, passes)
}

fn pass_ms(times: &TimeSummary, passes: &[String]) -> Option<f64> {
    let times: Vec<f64> = passes
        .iter()
        .filter_map(|p| times.pass(p))
        .map(|s| s.median)
        .collect();
    (!times.is_empty()).then(|| times.iter().sum())
}

/// Refuse sweeps whose axes cannot be measured together: two graph axes (a point extends
/// one graph), and scene fields with per-frame targets (their costs are of two kinds); and
/// a frame's wall time (`frame_wall`) as the cost of scene fields, which cost a build.
pub fn check_axes(sweeps: &[Sweep], frame_wall: bool) -> Result<Cost, Failure> {
    let cost = axes_cost(sweeps)?;
    match (cost, frame_wall) {
        (Cost::SweptPasses, true) => Ok(Cost::FrameWall),
        (Cost::Prefilter, true) => Err(Failure::Input(
            "--cost frame-wall times frames, but scene fields cost the scene's build".into(),
        )),
        (cost, _) => Ok(cost),
    }
}

fn axes_cost(sweeps: &[Sweep]) -> Result<Cost, Failure> {
    if sweeps.iter().filter(|s| s.is_graph()).count() > 1 {
        return Err(Failure::Input(
            "--sweep graph=... is given twice: a point extends one graph".into(),
        ));
    }
    let targets = || sweeps.iter().flat_map(|s| &s.targets);
    let per_frame = targets().filter(|t| t.is_per_frame()).count();
    match (per_frame, targets().count() - per_frame) {
        (_, 0) => Ok(Cost::SweptPasses),
        (0, _) => Ok(Cost::Prefilter),
        _ => Err(Failure::Input(
            "a scene field costs build time and the other targets frame time: sweep \
             scene:... fields apart from passes, resources and graphs"
                .into(),
        )),
    }
}

/// One point as measured, before its cost is known (a graph axis's costed passes are known
/// once every point's plan is).
struct Measured {
    point: Vec<usize>,
    settings: Vec<Setting>,
    times: TimeSummary,
    plan: kiln_graph::Plan,
    /// The prefilter's (wall ms, timestamp ms), for a sweep of scene fields.
    prefilter_ms: (Option<f64>, Option<f64>),
    error: ErrorReport,
}

/// Builds each point's scene when the sweep has scene fields, keeping the one built last.
struct Scenes {
    path: PathBuf,
    text: Option<String>,
    built: Option<Vec<Setting>>,
}

impl Scenes {
    fn new(path: &Path, sweeps: &[Sweep]) -> Result<Scenes, Failure> {
        let scene_fields = sweeps
            .iter()
            .flat_map(|s| &s.targets)
            .any(|t| !t.is_per_frame());
        Ok(Scenes {
            path: path.to_path_buf(),
            text: if scene_fields {
                Some(scene_axis::read_scene_text(path)?)
            } else {
                None
            },
            built: None,
        })
    }

    /// Put the scene of `settings` on the stage, and return its prefilter's wall ms and
    /// timestamp ms when `measure` asks for them.
    fn stage_for(
        &mut self,
        stage: &mut Stage,
        settings: &[Setting],
        measure: bool,
    ) -> Result<(Option<f64>, Option<f64>), Failure> {
        let Some(text) = &self.text else {
            return Ok((None, None));
        };
        let fields: Vec<Setting> = settings
            .iter()
            .filter(|s| !s.target.is_per_frame())
            .cloned()
            .collect();
        if self.built.as_ref() != Some(&fields) {
            stage.set_scene(scene_axis::scene_at(&self.path, text, &fields)?);
            self.built = Some(fields);
        }
        if !measure {
            return Ok((None, None));
        }
        let timestamps = stage
            .gpu_scene
            .environment
            .as_ref()
            .and_then(|e| e.prefilter_gpu_ms(&stage.gpu));
        let wall = match &stage.scene.environment {
            Some(kiln_scene::Environment::Map(map)) => {
                Some(scene_axis::prefilter_wall_ms(&stage.gpu, map, 3)?)
            }
            _ => None,
        };
        Ok((wall, timestamps))
    }
}

/// What a sweep measures against, and how it costs a point.
pub struct SweepOptions<'a> {
    /// Errors are against this graph; `None`: the sweep's highest setting.
    pub reference: Option<&'a Path>,
    /// Cost each point by its whole frame's wall time (`Cost::FrameWall`).
    pub frame_wall: bool,
}

pub fn run_sweep(
    stage: &mut Stage,
    graph: &Path,
    sweeps: &[Sweep],
    options: &SweepOptions,
    render: &RenderSettings,
    scene: &Path,
    on_point: &mut dyn FnMut(usize, usize, &str),
) -> Result<SweepReport, Failure> {
    let reference = options.reference;
    let cost = check_axes(sweeps, options.frame_wall)?;
    for s in sweeps.iter().filter(|s| s.is_graph()) {
        for value in &s.values {
            graph_axis::check(Path::new(value), graph)?;
        }
    }
    let mut scenes = Scenes::new(scene, sweeps)?;
    if cost == Cost::Prefilter
        && !matches!(
            stage.scene.environment,
            Some(kiln_scene::Environment::Map(_))
        )
    {
        return Err(Failure::Input(format!(
            "`{}` has no Hdr environment: a sweep of scene fields costs the environment \
             map's prefilter",
            scene.display()
        )));
    }
    let points = grid(sweeps);
    let against = match reference {
        Some(r) => stage.render(r, render)?,
        None => {
            let settings = settings_at(sweeps, &highest(sweeps));
            scenes.stage_for(stage, &settings, false)?;
            render_point(stage, graph, &settings, render)?
        }
    };
    let mut measured = Vec::new();
    for (i, point) in points.iter().enumerate() {
        let settings = settings_at(sweeps, point);
        let prefilter_ms = scenes.stage_for(stage, &settings, true)?;
        let rendered = render_point(stage, graph, &settings, render)?;
        on_point(i + 1, points.len(), &rendered.name);
        let error = ErrorReport::of(&against, &rendered).map_err(Failure::Input)?;
        measured.push(Measured {
            point: point.clone(),
            settings,
            times: rendered.times,
            plan: rendered.plan,
            prefilter_ms,
            error,
        });
    }
    // A graph axis costs the passes its graphs, and the input, do not all run alike.
    let mut graph_passes = Vec::new();
    if sweeps.iter().any(Sweep::is_graph) {
        let input = stage.plan(graph, render)?;
        let mut plans: Vec<&kiln_graph::Plan> = vec![&input];
        plans.extend(measured.iter().map(|m| &m.plan));
        graph_passes = differing_passes(&plans);
    }
    let mut all_costed: Vec<String> = graph_passes.clone();
    let mut results: Vec<PointResult> = measured
        .into_iter()
        .map(|m| {
            let mut passes = costed_passes(sweeps, &m.plan);
            passes.extend(graph_passes.iter().cloned());
            passes.sort();
            passes.dedup();
            all_costed.extend(passes.iter().cloned());
            PointResult {
                ms: match cost {
                    Cost::SweptPasses => pass_ms(&m.times, &passes),
                    Cost::Prefilter => m.prefilter_ms.0,
                    Cost::FrameWall => m.times.wall.map(|s| s.median),
                },
                prefilter_timestamp_ms: m.prefilter_ms.1,
                values: sweeps
                    .iter()
                    .zip(&m.point)
                    .map(|(s, &i)| s.values[i].clone())
                    .collect(),
                settings: m.settings,
                total_ms: m.times.total,
                flip_mean: m.error.flip.mean,
                rel_mse: m.error.rel_mse,
                psnr_db: m.error.psnr_db,
                pareto: false,
            }
        })
        .collect();
    all_costed.sort();
    all_costed.dedup();
    let front: Vec<(f64, f64)> = results
        .iter()
        .map(|p| (p.ms.unwrap_or(f64::INFINITY), p.flip_mean))
        .collect();
    for i in pareto_front(&front) {
        results[i].pareto = true;
    }
    Ok(SweepReport {
        graph: graph.display().to_string(),
        scene: scene.display().to_string(),
        width: render.size.0,
        height: render.size.1,
        frames: render.frames,
        adapter: stage.gpu.describe(),
        reference: match reference {
            Some(r) => r.display().to_string(),
            None => format!(
                "the highest setting ({})",
                describe(&settings_at(sweeps, &highest(sweeps)))
            ),
        },
        axes: sweeps.iter().map(Sweep::name).collect(),
        cost,
        costed_passes: match cost {
            Cost::SweptPasses => all_costed,
            Cost::Prefilter | Cost::FrameWall => Vec::new(),
        },
        points: results,
    })
}

/// A CSV field, quoted when it holds a comma or a quote.
fn csv_field(v: &str) -> String {
    if v.contains([',', '"']) {
        format!("\"{}\"", v.replace('"', "\"\""))
    } else {
        v.to_string()
    }
}

impl SweepReport {
    /// One row per point: the swept parameters, then the measurements.
    pub fn to_csv(&self) -> String {
        if self.points.is_empty() {
            return String::new();
        }
        let mut csv: Vec<String> = self.axes.clone();
        csv.push(self.cost.column().to_string());
        csv.extend(
            [
                "total_ms_median",
                "total_ms_q1",
                "total_ms_q3",
                "flip_mean",
                "rel_mse",
                "psnr_db",
                "pareto",
            ]
            .map(String::from),
        );
        let mut out = csv.join(",") + "\n";
        for p in &self.points {
            let mut row: Vec<String> = p.values.iter().map(|v| csv_field(v)).collect();
            let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
            row.push(opt(p.ms));
            row.push(opt(p.total_ms.map(|s| s.median)));
            row.push(opt(p.total_ms.map(|s| s.q1)));
            row.push(opt(p.total_ms.map(|s| s.q3)));
            row.push(format!("{}", p.flip_mean));
            row.push(opt(p.rel_mse));
            row.push(opt(p.psnr_db));
            row.push(p.pareto.to_string());
            out.push_str(&(row.join(",") + "\n"));
        }
        out
    }

    pub fn to_text(&self) -> String {
        let mut out = format!(
            "{} on {} at {}x{}, {} frames, on {}; errors against {}\n",
            self.graph,
            self.scene,
            self.width,
            self.height,
            self.frames,
            self.adapter,
            self.reference
        );
        for p in &self.points {
            let settings: Vec<String> = self
                .axes
                .iter()
                .zip(&p.values)
                .map(|(a, v)| format!("{a}={v}"))
                .collect();
            out.push_str(&format!(
                "{} {:<40} {:>10} ms cost {:>10} ms frame  FLIP {:.4}\n",
                if p.pareto { "*" } else { " " },
                settings.join(" "),
                p.ms.map_or("-".into(), |ms| format!("{ms:.3}")),
                p.total_ms
                    .map_or("-".into(), |s| format!("{:.3}", s.median)),
                p.flip_mean
            ));
        }
        out.push_str(&format!(
            "* on the Pareto front of the cost ({}) against FLIP mean\n",
            self.cost.describe()
        ));
        out
    }
}
