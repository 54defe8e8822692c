//! The editor's command line: `kiln-editor [GRAPH] [SCENE]`, with the defaults when they
//! are left out, and the smoke test's screenshot mode.

use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq)]
pub struct EditorArgs {
    pub graph: PathBuf,
    pub scene: PathBuf,
    pub shaders: PathBuf,
    pub screenshot: Option<PathBuf>,
    pub exit_after_frames: Option<u64>,
    pub size: (u32, u32),
}

pub const USAGE: &str = "usage: kiln-editor [GRAPH.graph.ron] [SCENE.scene.ron|.gltf|.glb] [--shaders DIR] [--size WxH] [--screenshot OUT.png] [--exit-after-frames N]";

/// The default graph: `forward_plus` where the scene can run it, else `minimal`; the
/// caller checks which. Both are found from the working folder, the repository root.
pub fn default_graph(root: &Path, forward_plus_runs: bool) -> PathBuf {
    root.join("graphs").join(if forward_plus_runs {
        "forward_plus.graph.ron"
    } else {
        "minimal.graph.ron"
    })
}

pub fn default_scene(root: &Path) -> PathBuf {
    root.join("assets/scenes/courtyard.scene.ron")
}

pub fn parse(args: impl IntoIterator<Item = String>) -> Result<EditorArgs, String> {
    let mut positional = Vec::new();
    let mut shaders = None;
    let mut screenshot = None;
    let mut exit_after_frames = None;
    let mut size = (1600, 900);
    let mut args = args.into_iter();
    while let Some(a) = args.next() {
        let mut value = |name: &str| {
            args.next()
                .ok_or_else(|| format!("{name} needs a value\n{USAGE}"))
        };
        match a.as_str() {
            "--shaders" => shaders = Some(PathBuf::from(value("--shaders")?)),
            "--screenshot" => screenshot = Some(PathBuf::from(value("--screenshot")?)),
            "--exit-after-frames" => {
                let v = value("--exit-after-frames")?;
                exit_after_frames = Some(
                    v.parse()
                        .map_err(|_| format!("--exit-after-frames: `{v}` is not a count"))?,
                );
            }
            "--size" => {
                let v = value("--size")?;
                size =
                    parse_size(&v).ok_or_else(|| format!("--size: `{v}` is not WIDTHxHEIGHT"))?;
            }
            "-h" | "--help" => return Err(USAGE.to_string()),
            s if s.starts_with('-') => return Err(format!("unknown option `{s}`\n{USAGE}")),
            _ => positional.push(PathBuf::from(a)),
        }
    }
    if positional.len() > 2 {
        return Err(format!("at most a graph and a scene\n{USAGE}"));
    }
    let root = PathBuf::from(".");
    let scene = positional
        .get(1)
        .cloned()
        .unwrap_or_else(|| default_scene(&root));
    let graph = positional
        .first()
        .cloned()
        .unwrap_or_else(|| default_graph(&root, true));
    Ok(EditorArgs {
        graph,
        scene,
        shaders: shaders.unwrap_or_else(|| root.join("shaders")),
        screenshot,
        exit_after_frames,
        size,
    })
}

fn parse_size(s: &str) -> Option<(u32, u32)> {
    let (w, h) = s.split_once('x')?;
    let (w, h) = (w.parse().ok()?, h.parse().ok()?);
    (w > 0 && h > 0 && w <= 8192 && h <= 8192).then_some((w, h))
}
