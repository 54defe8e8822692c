//! `kiln compare A.graph.ron B.graph.ron [C ...] SCENE`: every graph on one scene, camera
//! and size; GPU ms per pass (median and quartiles of the frames after the first), memory,
//! pass counts and the error against a reference (`--reference`, else the first graph):
//! FLIP, PSNR and relMSE on linear HDR. `-o DIR` writes the frames, the side-by-side, the
//! error maps, `report.json`, `report.md` and `index.html`.

use kiln_compare::gate::Gate;
use kiln_compare::rendered::RenderSettings;
use kiln_compare::run::{Request, run, write_folder};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct CompareArgs {
    /// The graphs, then the scene (*.scene.ron, .gltf or .glb) they render.
    #[arg(required = true, num_args = 2.., value_name = "GRAPH... SCENE")]
    pub paths: Vec<PathBuf>,
    /// Measure errors against this graph (a high-quality variant) instead of the first.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// The report folder to write.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Resolution, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = crate::parse_size)]
    pub size: (u32, u32),
    /// Frames rendered per graph; all but the first are timed.
    #[arg(long, default_value = "16", value_parser = clap::value_parser!(u32).range(1..=10000))]
    pub frames: u32,
    /// Where generic passes' shaders are.
    #[arg(long, default_value = "shaders")]
    pub shaders: PathBuf,
    /// The linear HDR texture relMSE is measured on (default: the float texture the
    /// output's writer reads).
    #[arg(long)]
    pub hdr: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value = "human")]
    pub format: CompareFormat,
    /// Exit 1 when a graph other than the first trips this, e.g. `flip_mean>0.05` or
    /// `ms>+10%` (repeatable; the metrics are listed in the README).
    #[arg(long = "fail-if", value_parser = Gate::parse)]
    pub fail_if: Vec<Gate>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum CompareFormat {
    Human,
    Json,
}

pub fn compare(args: &CompareArgs) -> ExitCode {
    let (scene, graphs) = args.paths.split_last().expect("clap asks for two paths");
    if graphs.len() < 2 && args.reference.is_none() {
        eprintln!("error: give two graphs or more, or one with --reference, then the scene");
        return ExitCode::from(2);
    }
    let request = Request {
        graphs: graphs.to_vec(),
        reference: args.reference.clone(),
        scene: scene.clone(),
        settings: RenderSettings {
            size: args.size,
            frames: args.frames,
            shaders: args.shaders.clone(),
            hdr: args.hdr.clone(),
        },
    };
    let outcome = match run(&request) {
        Ok(o) => o,
        Err(f) => {
            eprintln!("error: {}", f.message().trim_end());
            return ExitCode::from(f.exit_code());
        }
    };
    if let Some(dir) = &args.output {
        if let Err(e) = write_folder(dir, &outcome) {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        eprintln!("wrote {}", dir.display());
    }
    let c = &outcome.comparison;
    match args.format {
        CompareFormat::Human => print!("{}", c.to_text()),
        CompareFormat::Json => match serde_json::to_string_pretty(c) {
            Ok(j) => println!("{j}"),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        },
    }
    let failures: Vec<String> = args.fail_if.iter().flat_map(|g| g.failures(c)).collect();
    for f in &failures {
        eprintln!("failed: {f}");
    }
    if failures.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
