//! The editor's command line: `kiln-editor [GRAPH] [SCENE]`, with the defaults when they
//! are left out, and the smoke test's screenshot mode.

use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq)]
pub struct EditorArgs {
    pub graph: PathBuf,
    /// More graphs to open beside the first, to switch between on the same scene.
    pub also: Vec<PathBuf>,
    pub scene: PathBuf,
    pub shaders: PathBuf,
    pub screenshot: Option<PathBuf>,
    pub exit_after_frames: Option<u64>,
    /// Destroy the GPU device after this many frames, as a driver reset would: how the
    /// window test reaches the editor's recovery onto a new device.
    pub lose_device_after_frames: Option<u64>,
    pub size: (u32, u32),
}

pub const USAGE: &str = "usage: kiln-editor [GRAPH.graph.ron ...] [SCENE.scene.ron|.gltf|.glb] [--shaders DIR] [--size WxH] [--screenshot OUT.png] [--exit-after-frames N] [--lose-device-after-frames N]";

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
    let mut lose_device_after_frames = None;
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
            "--lose-device-after-frames" => {
                let v = value("--lose-device-after-frames")?;
                lose_device_after_frames =
                    Some(v.parse().map_err(|_| {
                        format!("--lose-device-after-frames: `{v}` is not a count")
                    })?);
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
    // Graphs are `*.graph.ron`; the one other file is the scene.
    let is_graph = |p: &PathBuf| p.to_string_lossy().ends_with(".graph.ron");
    let (mut graphs, scenes): (Vec<PathBuf>, Vec<PathBuf>) =
        positional.into_iter().partition(is_graph);
    if scenes.len() > 1 {
        return Err(format!("one scene at most, not {}\n{USAGE}", scenes.len()));
    }
    let root = PathBuf::from(".");
    let scene = scenes
        .first()
        .cloned()
        .unwrap_or_else(|| default_scene(&root));
    let graph = if graphs.is_empty() {
        default_graph(&root, true)
    } else {
        graphs.remove(0)
    };
    let also = graphs;
    Ok(EditorArgs {
        graph,
        also,
        scene,
        shaders: shaders.unwrap_or_else(|| root.join("shaders")),
        screenshot,
        exit_after_frames,
        lose_device_after_frames,
        size,
    })
}

fn parse_size(s: &str) -> Option<(u32, u32)> {
    let (w, h) = s.split_once('x')?;
    let (w, h) = (w.parse().ok()?, h.parse().ok()?);
    (w > 0 && h > 0 && w <= 8192 && h <= 8192).then_some((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(a: &[&str]) -> Result<EditorArgs, String> {
        parse(a.iter().map(|s| s.to_string()))
    }

    #[test]
    fn graphs_and_a_scene_in_any_order_with_defaults() {
        let a = args(&[]).unwrap();
        assert_eq!(a.graph, PathBuf::from("./graphs/forward_plus.graph.ron"));
        assert_eq!(
            a.scene,
            PathBuf::from("./assets/scenes/courtyard.scene.ron")
        );
        let a = args(&["s.scene.ron", "a.graph.ron", "b.graph.ron"]).unwrap();
        assert_eq!(
            (a.graph, a.also, a.scene),
            (
                "a.graph.ron".into(),
                vec!["b.graph.ron".into()],
                "s.scene.ron".into()
            )
        );
        assert!(args(&["a.scene.ron", "b.glb"]).is_err());
        assert!(args(&["--size", "0x10"]).is_err());
        assert!(args(&["--exit-after-frames", "x"]).is_err());
        assert!(args(&["--lose-device-after-frames", "-1"]).is_err());
        assert!(args(&["--bogus"]).is_err());
    }
}
