//! The log: reloads, saves and errors, and the diagnostics of the current graph text, each
//! of which selects the pass it is about.

use crate::log::Level;
use crate::session::{Selection, Session};

pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    let mut select = None;
    if let Some(compiled) = &session.compiled {
        let count = compiled.diagnostics.len();
        ui.label(format!("{count} diagnostics"));
        for d in &compiled.diagnostics {
            let text = compiled.describe(d);
            let color = if d.is_error() {
                egui::Color32::LIGHT_RED
            } else {
                egui::Color32::YELLOW
            };
            if ui
                .add(
                    egui::Label::new(egui::RichText::new(&text).color(color))
                        .sense(egui::Sense::click()),
                )
                .clicked()
                && let (Some(span), Some(desc)) = (d.span, &compiled.desc)
            {
                select = desc
                    .passes
                    .iter()
                    .find(|p| {
                        p.span.file == span.file
                            && p.span.start <= span.start
                            && span.end <= p.span.end
                    })
                    .map(|p| p.name.value.to_string());
            }
        }
        ui.separator();
    }
    if let Some(pass) = select {
        session.selection = Selection::Pass(pass);
    }
    egui::ScrollArea::vertical()
        .stick_to_bottom(true)
        .auto_shrink([false, false])
        .show(ui, |ui| {
            for e in &session.log.entries {
                let color = match e.level {
                    Level::Info => ui.visuals().text_color(),
                    Level::Warning => egui::Color32::YELLOW,
                    Level::Error => egui::Color32::LIGHT_RED,
                };
                ui.colored_label(color, format!("{:7.2}s  {}", e.time, e.text));
            }
        });
}
