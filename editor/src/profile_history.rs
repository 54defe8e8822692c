//! Per-pass GPU times and the CPU frame time over the last few hundred frames, for the
//! profiler panel.

use std::collections::VecDeque;

#[derive(Clone, Debug, Default)]
pub struct FrameSample {
    /// Milliseconds the editor's frame took on the CPU, UI included.
    pub cpu_ms: f64,
    pub passes: Vec<(String, f64)>,
}

pub const FRAMES_KEPT: usize = 300;

#[derive(Default)]
pub struct ProfileHistory {
    pub frames: VecDeque<FrameSample>,
}

impl ProfileHistory {
    pub fn push(&mut self, sample: FrameSample) {
        self.frames.push_back(sample);
        while self.frames.len() > FRAMES_KEPT {
            self.frames.pop_front();
        }
    }

    /// The passes seen in the kept frames, in the order of the newest frame first.
    pub fn pass_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for f in self.frames.iter().rev() {
            for (n, _) in &f.passes {
                if !names.contains(n) {
                    names.push(n.clone());
                }
            }
        }
        names
    }

    /// One pass's (frame number, ms) points.
    pub fn series(&self, pass: &str) -> Vec<[f64; 2]> {
        self.frames
            .iter()
            .enumerate()
            .filter_map(|(i, f)| {
                f.passes
                    .iter()
                    .find(|(n, _)| n == pass)
                    .map(|(_, ms)| [i as f64, *ms])
            })
            .collect()
    }

    pub fn cpu_series(&self) -> Vec<[f64; 2]> {
        self.frames
            .iter()
            .enumerate()
            .map(|(i, f)| [i as f64, f.cpu_ms])
            .collect()
    }
}
