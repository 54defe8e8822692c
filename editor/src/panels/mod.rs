//! The editor's dockable panels, one per file.

pub mod canvas;
pub mod inspector;
pub mod log_panel;
pub mod outliner;
pub mod profiler;
pub mod timeline;
pub mod viewport;
