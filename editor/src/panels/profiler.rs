//! The profiler: each pass's GPU milliseconds over the last few hundred frames, and the
//! CPU frame time.

use crate::session::Session;
use egui_plot::{Legend, Line, Plot, PlotPoints};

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
    Plot::new("pass times")
        .legend(Legend::default())
        .height(ui.available_height() * 0.6)
        .show(ui, |plot| {
            for pass in profile.pass_names() {
                plot.line(Line::new(
                    pass.clone(),
                    PlotPoints::from(profile.series(&pass)),
                ));
            }
            plot.line(Line::new(
                "CPU frame",
                PlotPoints::from(profile.cpu_series()),
            ));
        });
    egui::Grid::new("last frame").striped(true).show(ui, |ui| {
        for (pass, ms) in &last.passes {
            ui.label(pass);
            ui.label(format!("{ms:.3} ms"));
            ui.end_row();
        }
    });
}
