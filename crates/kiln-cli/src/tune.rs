//! `kiln tune GRAPH SCENE --param PASS.PARAM=v1,v2,... --budget 'flip_mean<=0.02'`: the
//! cheapest settings of the given parameters (the swept passes' GPU ms) whose error against
//! the reference (`--reference`, else the highest setting) stays within the budget, found
//! by narrowing ranges (`kiln_compare::search`). Writes a variant graph that extends the
//! input and patches only the tuned parameters. `--check-grid` also measures the whole grid
//! and reports how far the search's point is from the grid's best.

use kiln_compare::bench::{cost_ms, costed_passes, render_point};
use kiln_compare::rendered::{Failure, RenderSettings, Stage};
use kiln_compare::report::ErrorReport;
use kiln_compare::search::{Measure, Point, full_grid_best, narrowing_search};
use kiln_compare::sweep::{Sweep, highest, settings_at};
use kiln_compare::variant::{Target, describe, resource_declarations, variant_text};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct TuneArgs {
    pub graph: PathBuf,
    /// A *.scene.ron, .gltf or .glb file.
    pub scene: PathBuf,
    /// A parameter and its values, cheap to expensive (repeatable).
    #[arg(long = "param", required = true, value_parser = Sweep::parse)]
    pub params: Vec<Sweep>,
    /// The error allowed: `flip_mean<=X`, `rel_mse<=X` or `psnr>=X`.
    #[arg(long, value_parser = Budget::parse)]
    pub budget: Budget,
    /// Measure errors against this graph instead of the highest setting.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// The variant graph to write (default: NAME.tuned.graph.ron beside the graph).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Also measure the whole grid and compare the search's point with its best.
    #[arg(long)]
    pub check_grid: bool,
    #[arg(long, default_value = "640x360", value_parser = crate::parse_size)]
    pub size: (u32, u32),
    /// Frames rendered per point; all but the first are timed.
    #[arg(long, default_value = "8", value_parser = clap::value_parser!(u32).range(1..=10000))]
    pub frames: u32,
    #[arg(long, default_value = "shaders")]
    pub shaders: PathBuf,
}

#[derive(Clone, Copy, Debug)]
pub enum Budget {
    FlipMean(f64),
    RelMse(f64),
    Psnr(f64),
}

impl std::fmt::Display for Budget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Budget::FlipMean(v) => write!(f, "flip_mean<={v}"),
            Budget::RelMse(v) => write!(f, "rel_mse<={v}"),
            Budget::Psnr(v) => write!(f, "psnr>={v}"),
        }
    }
}

impl Budget {
    fn parse(text: &str) -> Result<Budget, String> {
        let number = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .ok_or_else(|| {
                    format!(
                        "--budget `{text}`: `{}` is not a number of 0 or more",
                        s.trim()
                    )
                })
        };
        let t = text.replace(' ', "");
        if let Some(v) = t.strip_prefix("flip_mean<=") {
            Ok(Budget::FlipMean(number(v)?))
        } else if let Some(v) = t.strip_prefix("rel_mse<=") {
            Ok(Budget::RelMse(number(v)?))
        } else if let Some(v) = t.strip_prefix("psnr>=") {
            Ok(Budget::Psnr(number(v)?))
        } else {
            Err(format!(
                "--budget `{text}`: expected flip_mean<=X, rel_mse<=X or psnr>=X"
            ))
        }
    }

    /// The error as the search minimizes against a limit: PSNR is negated.
    fn error_and_limit(self, e: &ErrorReport) -> (f64, f64) {
        match self {
            Budget::FlipMean(limit) => (e.flip.mean, limit),
            Budget::RelMse(limit) => (e.rel_mse.unwrap_or(f64::INFINITY), limit),
            Budget::Psnr(limit) => (-e.psnr_db.unwrap_or(f64::INFINITY), -limit),
        }
    }
}

/// `target` as a path relative to the folder `from`.
fn relative(from: &Path, target: &Path) -> PathBuf {
    let abs = |p: &Path| {
        std::fs::canonicalize(p)
            .unwrap_or_else(|_| std::path::absolute(p).unwrap_or(p.to_path_buf()))
    };
    let (from, target) = (abs(from), abs(target));
    let common = from
        .components()
        .zip(target.components())
        .take_while(|(a, b)| a == b)
        .count();
    let mut out = PathBuf::new();
    for _ in from.components().skip(common) {
        out.push("..");
    }
    for c in target.components().skip(common) {
        out.push(c);
    }
    out
}

pub fn tune(args: &TuneArgs) -> ExitCode {
    let fail = |f: &Failure| {
        eprintln!("error: {}", f.message().trim_end());
        ExitCode::from(f.exit_code())
    };
    // The result is a variant graph: it can hold pass parameters and resource fields only.
    if let Some(t) = args
        .params
        .iter()
        .flat_map(|s| &s.targets)
        .find(|t| matches!(t, Target::Graph | Target::Scene { .. }))
    {
        eprintln!(
            "error: --param {t}: kiln tune sets pass parameters and resource fields; \
             sweep graphs and scene fields with kiln bench"
        );
        return ExitCode::from(2);
    }
    let stage = match Stage::open(&args.scene) {
        Ok(s) => s,
        Err(f) => return fail(&f),
    };
    let render = RenderSettings {
        size: args.size,
        frames: args.frames,
        shaders: args.shaders.clone(),
        hdr: None,
    };
    let reference = match &args.reference {
        Some(r) => stage.render(r, &render),
        None => render_point(
            &stage,
            &args.graph,
            &settings_at(&args.params, &highest(&args.params)),
            &render,
        ),
    };
    let reference = match reference {
        Ok(r) => r,
        Err(f) => return fail(&f),
    };
    let mut cache: BTreeMap<Point, Measure> = BTreeMap::new();
    let mut measure = |point: &Point| -> Result<Measure, Failure> {
        if let Some(m) = cache.get(point) {
            return Ok(*m);
        }
        let settings = settings_at(&args.params, point);
        let rendered = render_point(&stage, &args.graph, &settings, &render)?;
        let error = ErrorReport::of(&reference, &rendered).map_err(Failure::Input)?;
        let (error, _) = args.budget.error_and_limit(&error);
        let cost = cost_ms(&rendered, &costed_passes(&args.params, &rendered.plan)).unwrap_or(0.0);
        let m = Measure { cost, error };
        eprintln!(
            "  {:<50} {cost:>9.3} ms  error {error:.5}",
            describe(&settings)
        );
        cache.insert(point.clone(), m);
        Ok(m)
    };
    let sizes: Vec<usize> = args.params.iter().map(|s| s.values.len()).collect();
    let limit = match args.budget {
        Budget::FlipMean(l) | Budget::RelMse(l) => l,
        Budget::Psnr(l) => -l,
    };
    let found = match narrowing_search(&sizes, limit, &mut measure) {
        Ok(f) => f,
        Err(f) => return fail(&f),
    };
    let grid: usize = sizes.iter().product();
    let searched = found.measured.len();
    let Some((point, best)) = found.best else {
        eprintln!("error: no setting measured is within the budget");
        return ExitCode::from(1);
    };
    let settings = settings_at(&args.params, &point);
    println!(
        "tuned: {} ({:.3} ms of {}, error {:.5}), {searched} of {grid} grid points measured",
        describe(&settings),
        best.cost,
        costed_passes(&args.params, &reference.plan).join(", "),
        best.error.abs()
    );
    if args.check_grid {
        match full_grid_best(&sizes, limit, &mut measure) {
            Ok(Some((grid_point, grid_best))) => println!(
                "the full grid's best: {} ({:.3} ms, error {:.5}); the search's point costs {:+.1}% of it{}",
                describe(&settings_at(&args.params, &grid_point)),
                grid_best.cost,
                grid_best.error.abs(),
                (best.cost / grid_best.cost - 1.0) * 100.0,
                if grid_point == point {
                    ", the same point"
                } else {
                    ""
                }
            ),
            Ok(None) => println!("the full grid has no point within the budget"),
            Err(f) => return fail(&f),
        }
    }
    let stem = args
        .graph
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = stem.strip_suffix(".graph.ron").unwrap_or(&stem).to_string();
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| args.graph.with_file_name(format!("{stem}.tuned.graph.ron")));
    let folder = output
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let base = relative(folder, &args.graph);
    let comment = format!(
        "kiln tune: the cheapest of {grid} settings with {} on {}: {:.3} ms, error {:.5}",
        args.budget,
        args.scene.display(),
        best.cost,
        best.error.abs()
    );
    let resources = match resource_declarations(&args.graph, &settings) {
        Ok(r) => r,
        Err(e) => return fail(&Failure::Input(e)),
    };
    let text = variant_text(
        &base.to_string_lossy(),
        &format!("{stem}_tuned"),
        &comment,
        &settings,
        &resources,
    );
    if let Err(e) = std::fs::write(&output, text) {
        eprintln!("error: cannot write `{}`: {e}", output.display());
        return ExitCode::from(2);
    }
    println!("wrote {}", output.display());
    ExitCode::SUCCESS
}
