//! The profiler: each pass's GPU milliseconds over the last few hundred frames, and the
//! CPU frame time, each on a plot of its own (a frame's CPU time dwarfs most passes).

use crate::session::Session;
use egui_plot::{Line, Plot, PlotPoints};

pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    let profile = &session.profile;
    let Some(last) = profile.frames.back() else {
        ui.label("no frames yet");
        return;
    };
    let gpu: f64 = last.passes.iter().map(|(_, ms)| ms).sum();
    ui.label(format!(
        "last frame: GPU {gpu:.2} ms over {} passes, CPU {:.2} ms",
        last.passes.len(),
        last.cpu_ms
    ));
    let height = (ui.available_height() * 0.3).max(40.0);
    Plot::new("pass times")
        .height(height)
        .y_axis_label("GPU ms")
        .show(ui, |plot| {
            for pass in profile.pass_names() {
                plot.line(Line::new(
                    pass.clone(),
                    PlotPoints::from(profile.series(&pass)),
                ));
            }
        });
    Plot::new("cpu frame")
        .height(height * 0.6)
        .y_axis_label("CPU ms")
        .show(ui, |plot| {
            plot.line(Line::new(
                "CPU frame",
                PlotPoints::from(profile.cpu_series()),
            ));
        });
    // The last frame's passes, slowest first.
    let mut passes = last.passes.clone();
    passes.sort_by(|a, b| b.1.total_cmp(&a.1));
    egui::ScrollArea::vertical().show(ui, |ui| {
        egui::Grid::new("last frame").striped(true).show(ui, |ui| {
            for (pass, ms) in &passes {
                ui.label(pass);
                ui.label(format!("{ms:.3} ms"));
                ui.end_row();
            }
        });
    });
}
