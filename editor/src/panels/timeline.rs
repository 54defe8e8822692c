//! The resource timeline: passes across, resources down, each resource's lifetime with the
//! passes that touch it; and the heap view (time across, offset down), with the plan's
//! memory figures.

use crate::session::{Selection, Session};
use egui::{Color32, Rect, Sense, Stroke, StrokeKind, pos2, vec2};

pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    let Some(plan) = session.live.plan() else {
        ui.label("no plan running");
        return;
    };
    let m = &plan.memory;
    let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
    ui.label(format!(
        "transient heap {:.2} MiB (naive {:.2}, lower bound {:.2}), physical {:.2} MiB",
        mib(m.heap_bytes),
        mib(m.naive_bytes),
        mib(m.lower_bound_bytes),
        mib(m.physical_bytes)
    ));
    let passes = plan.passes.len().max(1);
    let mut select = None;
    egui::ScrollArea::both()
        .auto_shrink([false, false])
        .show(ui, |ui| {
            let column = 26.0;
            let row = 16.0;
            let label_width = 140.0;
            let height = row * (plan.resources.len() + 1) as f32;
            let (rect, _) = ui.allocate_exact_size(
                vec2(label_width + column * passes as f32, height),
                Sense::hover(),
            );
            let painter = ui.painter_at(rect);
            for (i, p) in plan.passes.iter().enumerate() {
                let x = rect.min.x + label_width + column * i as f32;
                painter.text(
                    pos2(x + 2.0, rect.min.y),
                    egui::Align2::LEFT_TOP,
                    format!("{i}"),
                    egui::FontId::monospace(9.0),
                    Color32::GRAY,
                );
                let r = ui.interact(
                    Rect::from_min_size(pos2(x, rect.min.y), vec2(column, row)),
                    ui.scope_id().with(("pass", i)),
                    Sense::hover(),
                );
                r.on_hover_text(p.name.to_string());
            }
            for (j, r) in plan.resources.iter().enumerate() {
                let y = rect.min.y + row * (j + 1) as f32;
                let name_rect = Rect::from_min_size(pos2(rect.min.x, y), vec2(label_width, row));
                if ui
                    .interact(
                        name_rect,
                        ui.scope_id().with(("resource", j)),
                        Sense::click(),
                    )
                    .clicked()
                {
                    select = Some(r.name.to_string());
                }
                painter.text(
                    name_rect.min,
                    egui::Align2::LEFT_TOP,
                    &*r.name,
                    egui::FontId::proportional(11.0),
                    ui.visuals().text_color(),
                );
                let x0 = rect.min.x + label_width + column * r.lifetime.first as f32;
                let x1 = rect.min.x + label_width + column * (r.lifetime.last + 1) as f32;
                let color = match r.origin {
                    kiln_graph::desc::Origin::Transient => Color32::from_rgb(70, 110, 170),
                    kiln_graph::desc::Origin::Imported => Color32::from_rgb(120, 120, 120),
                    kiln_graph::desc::Origin::History => Color32::from_rgb(160, 110, 60),
                };
                painter.rect_filled(
                    Rect::from_min_max(pos2(x0, y + 2.0), pos2(x1, y + row - 2.0)),
                    2.0,
                    color,
                );
                for (i, p) in plan.passes.iter().enumerate() {
                    if let Some(a) = p.accesses.iter().find(|a| a.resource == r.name) {
                        let c = crate::graph_view::access_rgb(a.access);
                        let x = rect.min.x + label_width + column * (i as f32 + 0.5);
                        let mark = if a.access.writes() {
                            Color32::from_rgb(c[0], c[1], c[2])
                        } else {
                            Color32::WHITE
                        };
                        painter.circle_filled(pos2(x, y + row * 0.5), 3.5, mark);
                    }
                }
            }
            ui.add_space(8.0);
            ui.label("heap: passes across, offset down");
            let heap = m.heap_bytes.max(1) as f32;
            let (rect, _) = ui.allocate_exact_size(
                vec2(label_width + column * passes as f32, 160.0),
                Sense::hover(),
            );
            let painter = ui.painter_at(rect);
            painter.rect_stroke(
                rect,
                0.0,
                Stroke::new(1.0, Color32::GRAY),
                StrokeKind::Inside,
            );
            for r in &plan.resources {
                let Some(offset) = r.heap_offset else {
                    continue;
                };
                let x0 = rect.min.x + label_width + column * r.lifetime.first as f32;
                let x1 = rect.min.x + label_width + column * (r.lifetime.last + 1) as f32;
                let y0 = rect.min.y + rect.height() * offset as f32 / heap;
                let y1 = rect.min.y + rect.height() * (offset + r.heap_bytes) as f32 / heap;
                let block = Rect::from_min_max(pos2(x0, y0), pos2(x1, y1.max(y0 + 1.0)));
                painter.rect(
                    block,
                    0.0,
                    Color32::from_rgb(70, 110, 170),
                    Stroke::new(1.0, Color32::BLACK),
                    StrokeKind::Inside,
                );
                if block.height() > 10.0 {
                    painter.text(
                        block.min + vec2(2.0, 1.0),
                        egui::Align2::LEFT_TOP,
                        &*r.name,
                        egui::FontId::proportional(9.0),
                        Color32::WHITE,
                    );
                }
            }
        });
    if let Some(r) = select {
        session.selection = Selection::Resource(r);
    }
}
