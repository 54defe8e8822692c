//! Kiln's editor: a docked egui window that edits a graph, its scene and their entities
//! live, on the executor's own wgpu device, and never loses work.

pub mod animation_clock;
pub mod app;
pub mod args;
pub mod camera;
pub mod compare;
pub mod compiled;
pub mod display;
pub mod dock;
pub mod document;
pub mod entity_edit;
pub mod graph_edit;
pub mod graph_view;
pub mod layout_file;
pub mod live;
pub mod log;
pub mod panels;
pub mod profile_history;
pub mod recovery;
pub mod save;
pub mod scene_load;
pub mod scene_text_edit;
pub mod session;
pub mod watch;
pub mod window;

pub use app::EditorApp;
pub use session::Session;
