//! GPU times over several frames: the median and the quartiles, since one frame's time on a
//! shared machine is noise.

use kiln_render::FrameTimes;
use serde::Serialize;

/// A median with the quartiles around it, in ms.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spread {
    pub median: f64,
    pub q1: f64,
    pub q3: f64,
}

impl Spread {
    /// `None` for no values.
    pub fn of(values: &[f64]) -> Option<Spread> {
        if values.is_empty() {
            return None;
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        Some(Spread {
            median: quantile(&v, 0.5),
            q1: quantile(&v, 0.25),
            q3: quantile(&v, 0.75),
        })
    }
}

/// Linear interpolation between the closest ranks of sorted values.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let at = q * (sorted.len() - 1) as f64;
    let (low, high) = (at.floor() as usize, at.ceil() as usize);
    sorted[low] + (sorted[high] - sorted[low]) * (at - low as f64)
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimeSummary {
    /// Frames timed.
    pub frames: usize,
    /// Each pass that was timed, in execution order.
    pub passes: Vec<(String, Spread)>,
    /// The sum of the passes, frame by frame.
    pub total: Option<Spread>,
    /// Wall ms per frame, from the render call to the GPU finishing the frame: the figure
    /// that holds every pass's work where timestamps do not (lavapipe's compute passes).
    pub wall: Option<Spread>,
}

impl TimeSummary {
    pub fn of(frames: &[FrameTimes]) -> TimeSummary {
        let names: Vec<String> = frames
            .first()
            .map(|f| f.passes.iter().map(|(n, _)| n.to_string()).collect())
            .unwrap_or_default();
        let passes = names
            .into_iter()
            .filter_map(|name| {
                let values: Vec<f64> = frames
                    .iter()
                    .filter_map(|f| f.passes.iter().find(|(n, _)| **n == *name).map(|p| p.1))
                    .collect();
                Spread::of(&values).map(|s| (name, s))
            })
            .collect();
        let totals: Vec<f64> = frames
            .iter()
            .filter(|f| !f.passes.is_empty())
            .map(FrameTimes::total_ms)
            .collect();
        TimeSummary {
            frames: frames.len(),
            passes,
            total: Spread::of(&totals),
            wall: None,
        }
    }

    pub fn pass(&self, name: &str) -> Option<Spread> {
        self.passes.iter().find(|(n, _)| n == name).map(|(_, s)| *s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartiles_interpolate_between_ranks() {
        let s = Spread::of(&[4.0, 1.0, 3.0, 2.0, 5.0]).unwrap();
        assert_eq!((s.q1, s.median, s.q3), (2.0, 3.0, 4.0));
        let s = Spread::of(&[1.0, 2.0]).unwrap();
        assert_eq!((s.q1, s.median, s.q3), (1.25, 1.5, 1.75));
        assert!(Spread::of(&[]).is_none());
    }
}
