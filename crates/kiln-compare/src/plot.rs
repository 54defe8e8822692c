//! The sweep's plot: FLIP mean against the cost (the report's `cost`: GPU ms per frame, or
//! of a scene build) for every point, the Pareto front joined and labelled with its
//! settings. SVG, through plotters' SVG backend, which writes text as
//! SVG text and needs no font on the machine.

use crate::bench::{Cost, SweepReport};
use crate::graph_axis;
use plotters::prelude::*;
use std::path::Path;

pub fn write_svg(report: &SweepReport, path: &Path) -> Result<(), String> {
    let points: Vec<(f64, f64, bool, String)> = report
        .points
        .iter()
        .filter_map(|p| {
            let label: Vec<String> = report
                .axes
                .iter()
                .zip(&p.values)
                .map(|(a, v)| match a.as_str() {
                    "graph" => graph_axis::label(v),
                    _ => format!("{}={v}", a.rsplit('.').next().unwrap_or(a)),
                })
                .collect();
            p.ms.map(|ms| (ms, p.flip_mean, p.pareto, label.join(" ")))
        })
        .collect();
    if points.is_empty() {
        return Err("no point was timed (the adapter has no timestamp queries)".into());
    }
    let max_x = points.iter().map(|p| p.0).fold(0.0, f64::max) * 1.1 + 1e-6;
    let max_y = points.iter().map(|p| p.1).fold(0.0, f64::max) * 1.15 + 1e-6;
    let plotted = (|| -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{}: error against cost", report.graph),
                ("sans-serif", 18),
            )
            .margin(16)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..max_x, 0f64..max_y)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_desc(match report.cost {
                Cost::SweptPasses | Cost::FrameWall => format!(
                    "{}, median of {} frames ({})",
                    report.cost.describe(),
                    report.frames.saturating_sub(1).max(1),
                    report.adapter
                ),
                Cost::Prefilter => format!("{} ({})", report.cost.describe(), report.adapter),
            })
            .y_desc(format!("FLIP mean against {}", report.reference))
            .draw()?;
        chart.draw_series(
            points
                .iter()
                .map(|p| Circle::new((p.0, p.1), 4, RGBColor(150, 150, 150).filled())),
        )?;
        let mut front: Vec<&(f64, f64, bool, String)> = points.iter().filter(|p| p.2).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            // Segment by segment: some SVG renderers fill a polyline whatever its fill says.
            .draw_series(front.windows(2).map(|w| {
                PathElement::new(
                    vec![(w[0].0, w[0].1), (w[1].0, w[1].1)],
                    RED.stroke_width(2),
                )
            }))?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        for p in &front {
            chart.draw_series(std::iter::once(Circle::new((p.0, p.1), 5, RED.filled())))?;
            chart.draw_series(std::iter::once(Text::new(
                p.3.clone(),
                (p.0, p.1),
                ("sans-serif", 11).into_font().color(&BLACK),
            )))?;
        }
        chart.configure_series_labels().border_style(BLACK).draw()?;
        root.present()?;
        Ok(())
    })();
    plotted.map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}
