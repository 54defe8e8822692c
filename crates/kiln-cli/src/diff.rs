//! `kiln diff A.graph.ron B.graph.ron`: both graphs compiled with the same size, features,
//! limits and schedule, and their plans compared (`kiln_graph::plan::diff`). Exit 0 when
//! the plans are equal, 1 when they differ or a graph has errors (its diagnostics are
//! printed and nothing is compared), 2 for usage or I/O errors.

use crate::{Common, DiagFormatArg, ScheduleArg, exit_code, print_diagnostics};
use clap::ValueEnum;
use kiln_graph::plan::diff::diff_plans;
use kiln_graph::report::diff_to_text;
use kiln_graph::{
    CompileOptions, Diagnostics, FsLoader, Plan, SceneFeatures, ScheduleStrategy, Sources, compile,
    load_graph_with,
};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct DiffArgs {
    /// The first graph, A: what the differences are from.
    a: PathBuf,
    /// The second graph, B.
    b: PathBuf,
    #[command(flatten)]
    common: Common,
    /// `text`, or `json`: the fields `a`, `b`, `equal`, `passes`, `resources`,
    /// `transitions`, `edges`, `memory` and `other` (README, "Comparing plans").
    #[arg(long, value_enum, default_value = "text")]
    format: DiffFormat,
    /// Diagnostics format (written to stderr).
    #[arg(long, value_enum, default_value = "human")]
    diagnostics: DiagFormatArg,
    /// Output resolution both graphs are compiled at, WIDTHxHEIGHT.
    #[arg(long, default_value = "1920x1080", value_parser = crate::parse_size)]
    size: (u32, u32),
    /// Scene features both graphs are compiled for, comma separated, `all` or `none`.
    #[arg(long, default_value = "all", value_parser = crate::parse_features)]
    features: SceneFeatures,
    /// Take the features from this scene instead of `--features`.
    #[arg(long, conflicts_with = "features")]
    scene: Option<PathBuf>,
    /// Pass order of both plans.
    #[arg(long, value_enum, default_value = "declaration")]
    schedule: ScheduleArg,
}

#[derive(Clone, Copy, ValueEnum)]
enum DiffFormat {
    Text,
    Json,
}

pub fn diff(args: &DiffArgs) -> ExitCode {
    let features = match &args.scene {
        Some(path) => match kiln_scene::load(path) {
            Ok(scene) => scene.features(),
            Err(e) => return crate::scene_error(&e),
        },
        None => args.features,
    };
    let limits = match args.common.limits.profile() {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let options = CompileOptions {
        width: args.size.0,
        height: args.size.1,
        features,
        limits,
        schedule: match args.schedule {
            ScheduleArg::Declaration => ScheduleStrategy::Declaration,
            ScheduleArg::MinMemory => ScheduleStrategy::MinMemory,
        },
        read_back: Vec::new(),
        capture: Vec::new(),
    };
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let a = plan_of(&args.a, &options, &args.common, &mut sources, &mut diags);
    let b = plan_of(&args.b, &options, &args.common, &mut sources, &mut diags);
    diags.sort();
    print_diagnostics(&diags, &sources, args.diagnostics.into(), false);
    let io_error = diags.items.iter().any(|d| d.code == "io");
    let code = exit_code(&diags, args.common.deny_warnings, io_error);
    let (Some(a), Some(b)) = (a, b) else {
        return code;
    };
    if code != ExitCode::SUCCESS {
        return code;
    }
    let d = diff_plans(&a, &b);
    match args.format {
        DiffFormat::Text => print!("{}", diff_to_text(&d)),
        DiffFormat::Json => println!(
            "{}",
            serde_json::to_string_pretty(&d).expect("a diff is plain data")
        ),
    }
    if d.equal {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// One graph's plan, with the same shader path checks as `kiln compile`.
fn plan_of(
    graph: &Path,
    options: &CompileOptions,
    common: &Common,
    sources: &mut Sources,
    diags: &mut Diagnostics,
) -> Option<Plan> {
    // Its own diagnostics: the compiler yields no plan while they hold errors, and the
    // other graph's must not count.
    let mut own = Diagnostics::default();
    let desc = load_graph_with(
        graph,
        &mut FsLoader,
        &common.load_options(),
        sources,
        &mut own,
    );
    let plan = desc.and_then(|desc| {
        let mut library = common.shader_library(common.shader_folder(graph));
        kiln_shader::check_shader_paths(&desc, &mut library, sources, &mut own);
        compile(&desc, options, &mut own)
    });
    diags.extend(own);
    plan
}
