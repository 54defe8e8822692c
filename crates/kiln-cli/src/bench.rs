//! `kiln bench GRAPH SCENE --sweep PASS.PARAM=v1,v2,...`: every point of the grid of swept
//! targets rendered as a variant of the graph, with its cost and its FLIP, relMSE and PSNR
//! against the reference (`--reference`, else the highest setting swept: each axis's last
//! value). The cost is the GPU ms per frame of the swept passes (median of the frames after
//! the first), with `--cost frame-wall` the wall ms of the whole frame, or for a sweep of
//! scene fields the wall ms of the environment's prefilter on the GPU when the scene is built. `-o DIR` writes `sweep.csv`, `sweep.json` and `sweep.svg` (error
//! against cost, the Pareto front marked).

use kiln_compare::bench::{SweepOptions, run_sweep};
use kiln_compare::rendered::{RenderSettings, Stage};
use kiln_compare::sweep::Sweep;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct BenchArgs {
    pub graph: PathBuf,
    /// A *.scene.ron, .gltf or .glb file.
    pub scene: PathBuf,
    /// A target and its values, cheap to expensive (repeatable; several make a grid):
    /// a pass parameter `gtao.slices=1,2,3`; a resource field
    /// `@shadow_map.size=Fixed(512, 512),Fixed(1024, 1024)`; targets linked by `+` that
    /// take each value together; `graph=a.graph.ron,b.graph.ron`, graph files that each
    /// extend GRAPH (costed by the passes they do not all run alike); or a field of the
    /// scene file, `scene:environment.prefilter_samples=8,16,64`, costed by the wall time
    /// of the scene's IBL prefilter on the GPU (swept apart from the others).
    #[arg(long, required = true, value_parser = Sweep::parse)]
    pub sweep: Vec<Sweep>,
    /// Measure errors against this graph instead of the highest setting swept.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// The folder for sweep.csv, sweep.json and sweep.svg.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Resolution, WIDTHxHEIGHT.
    #[arg(long, default_value = "640x360", value_parser = crate::parse_size)]
    pub size: (u32, u32),
    /// Frames rendered per point; all but the first are timed.
    #[arg(long, default_value = "8", value_parser = clap::value_parser!(u32).range(1..=10000))]
    pub frames: u32,
    /// Where generic passes' shaders are.
    #[arg(long, default_value = "shaders")]
    pub shaders: PathBuf,
    /// What a point costs: `swept-passes`, the GPU ms of the passes the sweep changes,
    /// from timestamps; or `frame-wall`, the wall ms of the whole frame, from the render
    /// call to the GPU finishing it, for adapters whose timestamps miss work (lavapipe's
    /// compute passes). Scene fields always cost their build.
    #[arg(long, value_enum, default_value = "swept-passes")]
    pub cost: CostChoice,
    /// Output format.
    #[arg(long, value_enum, default_value = "human")]
    pub format: crate::compare::CompareFormat,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CostChoice {
    SweptPasses,
    FrameWall,
}

pub fn bench(args: &BenchArgs) -> ExitCode {
    let fail = |code: u8, message: &str| {
        eprintln!("error: {}", message.trim_end());
        ExitCode::from(code)
    };
    let mut stage = match Stage::open(&args.scene) {
        Ok(s) => s,
        Err(f) => return fail(f.exit_code(), f.message()),
    };
    let settings = RenderSettings {
        size: args.size,
        frames: args.frames,
        shaders: args.shaders.clone(),
        hdr: None,
    };
    let points: usize = args.sweep.iter().map(|s| s.values.len()).product();
    let bar = indicatif::ProgressBar::new(points as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points, {elapsed} ({msg})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let report = run_sweep(
        &mut stage,
        &args.graph,
        &args.sweep,
        &SweepOptions {
            reference: args.reference.as_deref(),
            frame_wall: args.cost == CostChoice::FrameWall,
        },
        &settings,
        &args.scene,
        &mut |done, _, name| {
            bar.set_position(done as u64);
            bar.set_message(name.to_string());
        },
    );
    bar.finish_and_clear();
    let report = match report {
        Ok(r) => r,
        Err(f) => return fail(f.exit_code(), f.message()),
    };
    let json = match serde_json::to_string_pretty(&report) {
        Ok(j) => j,
        Err(e) => return fail(2, &e.to_string()),
    };
    if let Some(dir) = &args.output {
        let written = std::fs::create_dir_all(dir)
            .map_err(|e| e.to_string())
            .and_then(|_| {
                std::fs::write(dir.join("sweep.csv"), report.to_csv()).map_err(|e| e.to_string())
            })
            .and_then(|_| std::fs::write(dir.join("sweep.json"), &json).map_err(|e| e.to_string()))
            .and_then(|_| kiln_compare::plot::write_svg(&report, &dir.join("sweep.svg")));
        if let Err(e) = written {
            return fail(2, &format!("{}: {e}", dir.display()));
        }
        eprintln!("wrote {}", dir.display());
    }
    match args.format {
        crate::compare::CompareFormat::Human => print!("{}", report.to_text()),
        crate::compare::CompareFormat::Json => println!("{json}"),
    }
    ExitCode::SUCCESS
}
