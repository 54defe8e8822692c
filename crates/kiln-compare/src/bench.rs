//! `kiln bench`'s sweep: every point of a grid of pass parameters rendered as a variant of
//! the graph, its GPU time and its error against the reference (`--reference`, else the
//! sweep's highest setting), and the Pareto front of time against error.

use crate::rendered::{Failure, RenderSettings, RenderedGraph, Stage};
use crate::report::ErrorReport;
use crate::sweep::{Sweep, grid, highest, pareto_front, settings_at};
use crate::timing::Spread;
use crate::variant::{
    OverlayLoader, Setting, Target, describe, resource_declarations, variant_path, variant_text,
};
use serde::Serialize;
use std::path::Path;

#[derive(Clone, Debug, Serialize)]
pub struct PointResult {
    /// The value on each axis.
    pub values: Vec<String>,
    pub settings: Vec<Setting>,
    /// The GPU ms of the swept passes: the sum of their medians. `None` on an adapter with
    /// no timestamps.
    pub ms: Option<f64>,
    /// The whole frame's GPU ms, median with quartiles.
    pub total_ms: Option<Spread>,
    pub flip_mean: f64,
    pub rel_mse: Option<f64>,
    pub psnr_db: Option<f64>,
    pub pareto: bool,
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
    /// Each swept axis's name (`gtao.slices`, `shadows.cascades+@shadow_map.layers`).
    pub axes: Vec<String>,
    pub points: Vec<PointResult>,
}

/// Render `graph` with `settings` applied, as the variant a sweep reads from memory.
pub fn render_point(
    stage: &Stage,
    graph: &Path,
    settings: &[Setting],
    render: &RenderSettings,
) -> Result<RenderedGraph, Failure> {
    let path = variant_path(graph, "sweep");
    let base = graph
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let resources = resource_declarations(graph, settings).map_err(Failure::Input)?;
    let text = variant_text(
        &base,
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
        }
    }
    passes.sort();
    passes.dedup();
    passes
}

/// The GPU ms of `passes` in a rendered point: the sum of their medians.
pub fn cost_ms(rendered: &RenderedGraph, passes: &[String]) -> Option<f64> {
    let times: Vec<f64> = passes
        .iter()
        .filter_map(|p| rendered.times.pass(p))
        .map(|s| s.median)
        .collect();
    (!times.is_empty()).then(|| times.iter().sum())
}

pub fn run_sweep(
    stage: &Stage,
    graph: &Path,
    sweeps: &[Sweep],
    reference: Option<&Path>,
    render: &RenderSettings,
    scene: &Path,
    on_point: &mut dyn FnMut(usize, usize, &str),
) -> Result<SweepReport, Failure> {
    let points = grid(sweeps);
    let against = match reference {
        Some(r) => stage.render(r, render)?,
        None => render_point(stage, graph, &settings_at(sweeps, &highest(sweeps)), render)?,
    };
    let mut results = Vec::new();
    for (i, point) in points.iter().enumerate() {
        let settings = settings_at(sweeps, point);
        let rendered = render_point(stage, graph, &settings, render)?;
        on_point(i + 1, points.len(), &rendered.name);
        let error = ErrorReport::of(&against, &rendered).map_err(Failure::Input)?;
        results.push(PointResult {
            ms: cost_ms(&rendered, &costed_passes(sweeps, &rendered.plan)),
            values: sweeps
                .iter()
                .zip(point)
                .map(|(s, &i)| s.values[i].clone())
                .collect(),
            settings,
            total_ms: rendered.times.total,
            flip_mean: error.flip.mean,
            rel_mse: error.rel_mse,
            psnr_db: error.psnr_db,
            pareto: false,
        });
    }
    let measured: Vec<(f64, f64)> = results
        .iter()
        .map(|p| (p.ms.unwrap_or(f64::INFINITY), p.flip_mean))
        .collect();
    for i in pareto_front(&measured) {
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
            None => format!("the highest setting ({})", against.name),
        },
        axes: sweeps.iter().map(Sweep::name).collect(),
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
        csv.extend(
            [
                "swept_ms",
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
                "{} {:<40} {:>10} ms swept {:>10} ms frame  FLIP {:.4}\n",
                if p.pareto { "*" } else { " " },
                settings.join(" "),
                p.ms.map_or("-".into(), |ms| format!("{ms:.3}")),
                p.total_ms
                    .map_or("-".into(), |s| format!("{:.3}", s.median)),
                p.flip_mean
            ));
        }
        out.push_str("* on the Pareto front of the swept passes' GPU ms against FLIP mean\n");
        out
    }
}
