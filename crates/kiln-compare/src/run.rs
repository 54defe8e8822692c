//! A whole comparison: every graph (and the reference, when one is given) rendered on one
//! stage, measured, and written to the report folder.

use crate::images;
use crate::metrics;
use crate::rendered::{Failure, RenderSettings, RenderedGraph, Stage};
use crate::report::{Comparison, GraphReport, Images};
use std::path::{Path, PathBuf};

pub struct Request {
    pub graphs: Vec<PathBuf>,
    /// Errors are measured against this graph's frame; without it, against the first
    /// graph's.
    pub reference: Option<PathBuf>,
    pub scene: PathBuf,
    pub settings: RenderSettings,
}

pub struct Outcome {
    pub comparison: Comparison,
    pub rendered: Vec<RenderedGraph>,
    pub reference: Option<RenderedGraph>,
}

pub fn run(request: &Request) -> Result<Outcome, Failure> {
    let stage = Stage::open(&request.scene)?;
    let mut rendered = Vec::new();
    for g in &request.graphs {
        rendered.push(stage.render(g, &request.settings)?);
    }
    let reference = match &request.reference {
        Some(r) => Some(stage.render(r, &request.settings)?),
        None => None,
    };
    let comparison = summarize(
        &request.scene,
        &request.settings,
        &stage.gpu.describe(),
        &rendered,
        reference.as_ref(),
    )
    .map_err(Failure::Input)?;
    Ok(Outcome {
        comparison,
        rendered,
        reference,
    })
}

/// The file name stem of the `index`th graph's images: numbered, since two graphs may
/// share a name.
fn stem(index: usize, graph: &RenderedGraph) -> String {
    let safe: String = graph
        .name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{index}_{safe}")
}

pub fn summarize(
    scene: &Path,
    settings: &RenderSettings,
    adapter: &str,
    rendered: &[RenderedGraph],
    reference: Option<&RenderedGraph>,
) -> Result<Comparison, String> {
    let first = rendered.first().ok_or("no graph to compare")?;
    let against = reference.unwrap_or(first);
    let mut graphs = Vec::new();
    for (i, g) in rendered.iter().enumerate() {
        let measured = reference.is_some() || i > 0;
        let s = stem(i, g);
        let images = Images {
            frame: format!("{s}.png"),
            flip: measured.then(|| format!("{s}.flip.png")),
            difference: measured.then(|| format!("{s}.difference.png")),
        };
        graphs.push(GraphReport::of(
            g,
            measured.then_some(against),
            first,
            images,
        )?);
    }
    Ok(Comparison {
        scene: scene.display().to_string(),
        width: settings.size.0,
        height: settings.size.1,
        frames: settings.frames,
        adapter: adapter.to_string(),
        reference: against.name.clone(),
        graphs,
    })
}

/// Write the report folder: the frames, side by side, the error maps, `report.json`,
/// `report.md` and `index.html`.
pub fn write_folder(dir: &Path, outcome: &Outcome) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    let c = &outcome.comparison;
    let against = outcome.reference.as_ref().unwrap_or(&outcome.rendered[0]);
    let reference_image = match &outcome.reference {
        Some(r) => {
            images::write_frame(&dir.join("reference.png"), &r.frame)?;
            "reference.png".to_string()
        }
        None => c.graphs[0].images.frame.clone(),
    };
    for (g, report) in outcome.rendered.iter().zip(&c.graphs) {
        images::write_frame(&dir.join(&report.images.frame), &g.frame)?;
        if let (Some(flip), Some(e)) = (&report.images.flip, &report.error) {
            images::write_flip_map(&dir.join(flip), g.frame.width, g.frame.height, &e.flip.map)?;
        }
        if let Some(difference) = &report.images.difference {
            let steps = metrics::step_difference(&against.frame, &g.frame)?;
            images::write_heatmap(&dir.join(difference), g.frame.width, g.frame.height, &steps)?;
        }
    }
    let mut frames: Vec<&metrics::Rgba8Frame> = outcome.rendered.iter().map(|g| &g.frame).collect();
    if let Some(r) = &outcome.reference {
        frames.push(&r.frame);
    }
    images::write_side_by_side(&dir.join("side_by_side.png"), &frames)?;
    let write = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text).map_err(|e| format!("cannot write `{name}`: {e}"))
    };
    let json = serde_json::to_string_pretty(c).map_err(|e| e.to_string())?;
    write("report.json", &json)?;
    let markdown = c.to_markdown();
    write("report.md", &markdown)?;
    write(
        "index.html",
        &crate::html::index_html(c, &reference_image, &c.to_text()),
    )?;
    Ok(())
}
