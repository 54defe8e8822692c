//! The comparison of rendered graphs: per graph its times, memory and pass count, its error
//! against the reference (the `--reference` graph, else the first graph), and what differs
//! from the first graph's plan. Written as `report.json`, `report.md` and a terminal table.

use crate::changes::{PassChange, pass_changes};
use crate::metrics::{self, Flip};
use crate::rendered::RenderedGraph;
use crate::timing::{Spread, TimeSummary};
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub frames: u32,
    pub adapter: String,
    /// What the errors are measured against: the reference graph's name, or the first
    /// graph's.
    pub reference: String,
    pub graphs: Vec<GraphReport>,
}

#[derive(Clone, Debug, Serialize)]
pub struct GraphReport {
    pub name: String,
    pub path: String,
    pub passes: usize,
    pub culled: usize,
    pub heap_bytes: u64,
    pub physical_bytes: u64,
    pub times: TimeSummary,
    /// `None` for the graph the errors are measured against.
    pub error: Option<ErrorReport>,
    /// Against the first graph's plan (empty for the first).
    pub changes: Vec<PassChange>,
    /// The image files written for it, relative to the report folder.
    pub images: Images,
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct Images {
    pub frame: String,
    pub flip: Option<String>,
    pub difference: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ErrorReport {
    pub flip: Flip,
    /// dB; `None` when the frames are equal (infinite).
    pub psnr_db: Option<f64>,
    /// On the linear HDR frames, when both have one (`hdr_resource`).
    pub rel_mse: Option<f64>,
    pub hdr_resource: Option<String>,
    pub max_steps: u8,
    pub pixels_over_3_steps: usize,
}

impl ErrorReport {
    pub fn of(reference: &RenderedGraph, test: &RenderedGraph) -> Result<ErrorReport, String> {
        let flip = metrics::flip(&reference.frame, &test.frame)?;
        let psnr = metrics::psnr(&reference.frame, &test.frame)?;
        let rel_mse = match (&reference.hdr, &test.hdr) {
            (Some((_, r)), Some((_, t))) => Some(metrics::rel_mse(r, t)?),
            _ => None,
        };
        let steps = metrics::step_difference(&reference.frame, &test.frame)?;
        Ok(ErrorReport {
            flip,
            psnr_db: psnr.is_finite().then_some(psnr),
            rel_mse,
            hdr_resource: test.hdr.as_ref().map(|(n, _)| n.clone()),
            max_steps: steps.iter().copied().max().unwrap_or(0),
            pixels_over_3_steps: steps.iter().filter(|&&s| s > 3).count(),
        })
    }
}

impl GraphReport {
    pub fn of(
        graph: &RenderedGraph,
        against: Option<&RenderedGraph>,
        first: &RenderedGraph,
        images: Images,
    ) -> Result<GraphReport, String> {
        Ok(GraphReport {
            name: graph.name.clone(),
            path: graph.path.display().to_string(),
            passes: graph.plan.passes.len(),
            culled: graph.plan.culled.len(),
            heap_bytes: graph.plan.memory.heap_bytes,
            physical_bytes: graph.plan.memory.physical_bytes,
            times: graph.times.clone(),
            error: against.map(|r| ErrorReport::of(r, graph)).transpose()?,
            changes: if std::ptr::eq(graph, first) {
                Vec::new()
            } else {
                pass_changes(&first.plan, &graph.plan)
            },
            images,
        })
    }

    pub fn total_ms(&self) -> Option<f64> {
        self.times.total.map(|s| s.median)
    }
}

fn mib(bytes: u64) -> String {
    format!("{:.2} MiB", bytes as f64 / (1024.0 * 1024.0))
}

fn spread(s: Option<Spread>) -> String {
    s.map_or("-".into(), |s| {
        format!("{:.3} [{:.3}, {:.3}]", s.median, s.q1, s.q3)
    })
}

fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => format!("{:+.1}%", (a / b - 1.0) * 100.0),
        _ => "-".into(),
    }
}

impl Comparison {
    /// The terminal table: one row per graph, then each pass's median ms per graph.
    pub fn to_text(&self) -> String {
        let mut out = format!(
            "{} at {}x{}, {} frames, on {}; errors against {}\n\n",
            self.scene, self.width, self.height, self.frames, self.adapter, self.reference
        );
        out.push_str(&format!(
            "{:<28} {:>28} {:>8} {:>7} {:>12} {:>10} {:>9} {:>10}\n",
            "graph",
            "GPU ms (median [q1, q3])",
            "vs 1st",
            "passes",
            "heap",
            "FLIP mean",
            "PSNR dB",
            "relMSE"
        ));
        let first = self.graphs.first().and_then(GraphReport::total_ms);
        for g in &self.graphs {
            let (flip, psnr, rel) = match &g.error {
                Some(e) => (
                    format!("{:.4}", e.flip.mean),
                    e.psnr_db.map_or("inf".into(), |p| format!("{p:.2}")),
                    e.rel_mse.map_or("-".into(), |r| format!("{r:.2e}")),
                ),
                None => ("(ref)".into(), "".into(), "".into()),
            };
            out.push_str(&format!(
                "{:<28} {:>28} {:>8} {:>7} {:>12} {:>10} {:>9} {:>10}\n",
                g.name,
                spread(g.times.total),
                ratio(g.total_ms(), first),
                g.passes,
                mib(g.heap_bytes),
                flip,
                psnr,
                rel
            ));
        }
        out.push_str("\nper pass, median GPU ms:\n");
        out.push_str(&format!("{:<24}", "pass"));
        for g in &self.graphs {
            out.push_str(&format!(" {:>16}", truncate(&g.name, 16)));
        }
        out.push('\n');
        for pass in self.pass_names() {
            out.push_str(&format!("{pass:<24}"));
            for g in &self.graphs {
                let ms = g
                    .times
                    .pass(&pass)
                    .map_or("-".into(), |s| format!("{:.3}", s.median));
                out.push_str(&format!(" {ms:>16}"));
            }
            out.push('\n');
        }
        for g in self.graphs.iter().skip(1) {
            if g.changes.is_empty() {
                out.push_str(&format!(
                    "\n{}: the same passes and parameters as {}\n",
                    g.name, self.graphs[0].name
                ));
            } else {
                out.push_str(&format!("\n{} against {}:\n", g.name, self.graphs[0].name));
                for c in &g.changes {
                    out.push_str(&format!("  {}\n", c.describe()));
                }
            }
        }
        out
    }

    /// Every timed pass of any graph, the first graph's order first.
    pub fn pass_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for g in &self.graphs {
            for (p, _) in &g.times.passes {
                if !names.contains(p) {
                    names.push(p.clone());
                }
            }
        }
        names
    }

    /// `report.md`: the tables, with the images linked.
    pub fn to_markdown(&self) -> String {
        let mut md = format!(
            "# Comparison on {}\n\n{}x{}, {} frames timed after the first, on {}. Errors are against {}.\n\n",
            self.scene, self.width, self.height, self.frames, self.adapter, self.reference
        );
        md.push_str("| graph | GPU ms, median [q1, q3] | vs first | passes (culled) | heap | physical | FLIP mean [q1, median, q3] | PSNR dB | relMSE |\n|---|---|---|---|---|---|---|---|---|\n");
        let first = self.graphs.first().and_then(GraphReport::total_ms);
        for g in &self.graphs {
            let (flip, psnr, rel) = match &g.error {
                Some(e) => (
                    format!(
                        "{:.4} [{:.4}, {:.4}, {:.4}]",
                        e.flip.mean, e.flip.q1, e.flip.median, e.flip.q3
                    ),
                    e.psnr_db.map_or("∞".into(), |p| format!("{p:.2}")),
                    e.rel_mse.map_or("-".into(), |r| format!("{r:.3e}")),
                ),
                None => ("reference".into(), "".into(), "".into()),
            };
            md.push_str(&format!(
                "| {} | {} | {} | {} ({}) | {} | {} | {} | {} | {} |\n",
                g.name,
                spread(g.times.total),
                ratio(g.total_ms(), first),
                g.passes,
                g.culled,
                mib(g.heap_bytes),
                mib(g.physical_bytes),
                flip,
                psnr,
                rel
            ));
        }
        md.push_str("\n## Per pass, median GPU ms\n\n| pass |");
        for g in &self.graphs {
            md.push_str(&format!(" {} |", g.name));
        }
        md.push_str("\n|---|");
        md.push_str(&"---|".repeat(self.graphs.len()));
        md.push('\n');
        for pass in self.pass_names() {
            md.push_str(&format!("| {pass} |"));
            for g in &self.graphs {
                let ms = g
                    .times
                    .pass(&pass)
                    .map_or("-".into(), |s| format!("{:.3}", s.median));
                md.push_str(&format!(" {ms} |"));
            }
            md.push('\n');
        }
        md.push_str("\n## Images\n\n![side by side](side_by_side.png)\n\n");
        for g in &self.graphs {
            md.push_str(&format!("- {}: [frame]({})", g.name, g.images.frame));
            if let Some(f) = &g.images.flip {
                md.push_str(&format!(", [FLIP error]({f})"));
            }
            if let Some(d) = &g.images.difference {
                md.push_str(&format!(", [|difference|]({d})"));
            }
            md.push('\n');
        }
        for g in self.graphs.iter().skip(1) {
            md.push_str(&format!(
                "\n## {} against {}\n\n",
                g.name, self.graphs[0].name
            ));
            if g.changes.is_empty() {
                md.push_str("The same passes and parameters.\n");
            }
            for c in &g.changes {
                md.push_str(&format!("- `{}`\n", c.describe()));
            }
        }
        md
    }
}

fn truncate(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}
