//! The split view: a second open graph run on the same scene, from the same camera, at the
//! same size, beside the shown one; a heatmap of where their frames differ, and each one's
//! GPU milliseconds and transient memory.

use crate::compiled::CompiledGraph;
use kiln_compare::metrics::{self, Rgba8Frame};
use kiln_render::{Executor, FrameTimes, FrameView};
use std::path::PathBuf;

pub struct Comparison {
    pub graph: PathBuf,
    pub text: String,
    pub compiled: Option<CompiledGraph>,
    pub executor: Option<Executor>,
    pub error: Option<String>,
    pub times: FrameTimes,
    /// The size and features the executor was made for.
    made_for: Option<((u32, u32), kiln_graph::SceneFeatures)>,
}

/// How two frames differ, measured as `kiln compare` measures it (`kiln_compare::metrics`).
#[derive(Clone, Debug, PartialEq)]
pub struct Difference {
    pub width: u32,
    pub height: u32,
    /// Per pixel, the largest channel difference in 8-bit steps.
    pub steps: Vec<u8>,
    pub mean_steps: f64,
    pub max_steps: u8,
    pub pixels_over_3_steps: usize,
    /// FLIP's mean error of the second frame against the first.
    pub flip_mean: f64,
    /// dB; `None` when the frames are equal.
    pub psnr_db: Option<f64>,
}

impl Difference {
    /// `a` and `b` are RGBA8 images of `width` x `height`; alpha is not compared.
    pub fn of(width: u32, height: u32, a: &[u8], b: &[u8]) -> Option<Difference> {
        if a.len() != b.len() || a.len() != (width * height * 4) as usize {
            return None;
        }
        let frame = |bytes: &[u8]| Rgba8Frame {
            width,
            height,
            rgba: bytes.to_vec(),
        };
        let (a, b) = (frame(a), frame(b));
        let steps = metrics::step_difference(&a, &b).ok()?;
        let flip = metrics::flip(&a, &b).ok()?;
        let psnr = metrics::psnr(&a, &b).ok()?;
        let mean_steps = steps.iter().map(|&s| s as f64).sum::<f64>() / steps.len().max(1) as f64;
        Some(Difference {
            width,
            height,
            max_steps: steps.iter().copied().max().unwrap_or(0),
            pixels_over_3_steps: steps.iter().filter(|&&s| s > 3).count(),
            mean_steps,
            steps,
            flip_mean: flip.mean,
            psnr_db: psnr.is_finite().then_some(psnr),
        })
    }

    /// The heatmap `kiln compare` writes: FLIP's magma map, full at
    /// `kiln_compare::images::HEATMAP_FULL_SCALE_STEPS` steps.
    pub fn heatmap(&self) -> egui::ColorImage {
        let rgb = kiln_compare::images::heatmap_rgb(self.width, self.height, &self.steps);
        egui::ColorImage::from_rgb([self.width as usize, self.height as usize], &rgb)
    }
}

impl Comparison {
    /// Drop what was made on a device that was lost; it is made again on the next one.
    pub fn forget_device(&mut self) {
        self.executor = None;
        self.made_for = None;
    }

    pub fn new(graph: PathBuf) -> Result<Comparison, String> {
        let text =
            std::fs::read_to_string(&graph).map_err(|e| format!("{}: {e}", graph.display()))?;
        Ok(Comparison {
            graph,
            text,
            compiled: None,
            executor: None,
            error: None,
            times: FrameTimes::default(),
            made_for: None,
        })
    }

    /// Compile and make the executor when the size or the scene's features changed.
    pub fn follow(&mut self, session: &mut crate::session::Session) {
        let size = session
            .live
            .plan()
            .map_or(session.size, |p| (p.width, p.height));
        let features = session.features();
        if self.made_for == Some((size, features)) {
            return;
        }
        self.made_for = Some((size, features));
        let compiled = CompiledGraph::compile(
            &self.graph,
            &self.text,
            features,
            size,
            &[],
            &mut session.library,
        );
        self.error = compiled.errors().next().map(|d| compiled.describe(d));
        self.executor = match &compiled.plan {
            Some(plan) => match session.live.make_executor(
                plan.clone(),
                compiled.shaders.clone(),
                self.executor.take(),
            ) {
                Ok(e) => Some(e),
                Err(e) => {
                    self.error = Some(e);
                    None
                }
            },
            None => None,
        };
        self.compiled = Some(compiled);
    }

    /// Render this graph's frame from `view` and read it back, with the shown frame's
    /// bytes to compare against.
    pub fn render(
        &mut self,
        session: &mut crate::session::Session,
        view: &FrameView,
    ) -> Option<Vec<u8>> {
        let executor = self.executor.as_mut()?;
        match session.live.render_with(executor, view) {
            Ok(t) => self.times = t,
            Err(e) => {
                self.error = Some(e);
                return None;
            }
        }
        let output = self.compiled.as_ref()?.desc.as_ref()?.output.value.clone();
        let texture = self.executor.as_ref()?.texture(&output)?;
        kiln_render::readback::read_texture(&session.live.gpu, texture)
            .ok()
            .map(|t| t.bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_difference_counts_steps_per_pixel_and_ignores_alpha() {
        let a = [10u8, 20, 30, 255, 0, 0, 0, 255];
        let mut b = a;
        let same = Difference::of(2, 1, &a, &b).unwrap();
        assert_eq!(
            (same.max_steps, same.flip_mean, same.psnr_db),
            (0, 0.0, None)
        );
        b[1] = 25; // 5 steps of green in the first pixel
        b[7] = 0; // alpha only in the second
        let d = Difference::of(2, 1, &a, &b).unwrap();
        assert_eq!(d.steps, vec![5, 0]);
        assert_eq!((d.max_steps, d.pixels_over_3_steps), (5, 1));
        assert!((d.mean_steps - 2.5).abs() < 1e-12);
        assert!(d.flip_mean > 0.0 && d.psnr_db.is_some());
        assert!(Difference::of(3, 1, &a, &b).is_none(), "sizes must match");
        let heat = d.heatmap();
        assert_ne!(heat.pixels[0], heat.pixels[1], "a difference shows");
    }
}
