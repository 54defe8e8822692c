//! The docked layout: which panels exist and where they sit. It is saved when the editor
//! closes and restored when it opens.

use egui_dock::DockState;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Panel {
    Viewport,
    Canvas,
    Inspector,
    Outliner,
    Timeline,
    Profiler,
    Log,
}

impl Panel {
    pub const ALL: [Panel; 7] = [
        Panel::Viewport,
        Panel::Canvas,
        Panel::Inspector,
        Panel::Outliner,
        Panel::Timeline,
        Panel::Profiler,
        Panel::Log,
    ];

    pub fn title(self) -> &'static str {
        match self {
            Panel::Viewport => "Viewport",
            Panel::Canvas => "Graph",
            Panel::Inspector => "Inspector",
            Panel::Outliner => "Outliner",
            Panel::Timeline => "Resources",
            Panel::Profiler => "Profiler",
            Panel::Log => "Log",
        }
    }
}

/// Every panel in view at once: viewport and graph side by side over the timeline,
/// profiler and log, with the outliner above the inspector on the right.
pub fn default_layout() -> DockState<Panel> {
    let mut state = DockState::new(vec![Panel::Viewport]);
    let tree = state.main_surface_mut();
    let [main, right] = tree.split_right(egui_dock::NodeIndex::root(), 0.76, vec![Panel::Outliner]);
    tree.split_below(right, 0.4, vec![Panel::Inspector]);
    let [top, bottom] = tree.split_below(main, 0.62, vec![Panel::Timeline]);
    tree.split_right(top, 0.5, vec![Panel::Canvas]);
    let [_timeline, rest] = tree.split_right(bottom, 0.4, vec![Panel::Profiler]);
    tree.split_right(rest, 0.5, vec![Panel::Log]);
    state
}

/// Where the layout is kept: the user's configuration folder.
pub fn layout_file() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("kiln").join("dock.ron"))
}

pub fn load(path: Option<&std::path::Path>) -> DockState<Panel> {
    let restored = path
        .and_then(|p| std::fs::read_to_string(p).ok())
        .and_then(|t| ron::from_str::<DockState<Panel>>(&t).ok());
    match restored {
        // A saved layout that lost a panel (closed by hand) still gets every panel back.
        Some(state) if Panel::ALL.iter().all(|p| state.find_tab(p).is_some()) => state,
        _ => default_layout(),
    }
}

pub fn save(path: &std::path::Path, state: &DockState<Panel>) -> std::io::Result<()> {
    if let Some(folder) = path.parent() {
        std::fs::create_dir_all(folder)?;
    }
    let text = ron::to_string(state).map_err(std::io::Error::other)?;
    crate::save::write_atomic(path, text.as_bytes())
}
