//! Comparing render graphs on one scene: the metrics (`metrics`), a graph rendered for
//! comparison with its times and memory (`rendered`), the images and the report folder
//! `kiln compare` writes (`report`), and the `--fail-if` gates (`gate`).

pub mod bench;
pub mod changes;
pub mod gate;
pub mod graph_axis;
pub mod html;
pub mod images;
pub mod metrics;
pub mod plot;
pub mod rendered;
pub mod report;
pub mod run;
pub mod scene_axis;
pub mod search;
pub mod sweep;
pub mod timing;
pub mod variant;
