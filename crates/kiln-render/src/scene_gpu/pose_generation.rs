//! Which pose the posed vertex buffers hold. The document's pose moves on (an upload, a
//! `pose::pose`, a transform edit) by bumping `wanted`; a frame that records the posing
//! dispatch brings `posed` up to the generation it recorded. Several views and executors
//! share one uploaded scene through `&GpuScene`, so the first frame recorded after a change
//! poses it and the others find it current; an unchanged pose costs nothing.

use std::sync::atomic::{AtomicU64, Ordering};

pub struct PoseGeneration {
    wanted: u64,
    posed: AtomicU64,
}

impl Default for PoseGeneration {
    /// A fresh upload: its posed buffers hold nothing yet.
    fn default() -> PoseGeneration {
        PoseGeneration {
            wanted: 1,
            posed: AtomicU64::new(0),
        }
    }
}

impl PoseGeneration {
    /// The document's pose changed: the posed buffers are stale until a frame poses them.
    pub fn moved(&mut self) {
        self.wanted += 1;
    }

    /// The generation the posed buffers lag behind, if they do.
    pub fn stale(&self) -> Option<u64> {
        (self.posed.load(Ordering::Acquire) < self.wanted).then_some(self.wanted)
    }

    /// A frame that poses `generation` was recorded for submission. A later generation
    /// already recorded stays.
    pub fn posed(&self, generation: u64) {
        self.posed.fetch_max(generation, Ordering::AcqRel);
    }

    pub fn wanted(&self) -> u64 {
        self.wanted
    }

    pub fn current(&self) -> u64 {
        self.posed.load(Ordering::Acquire)
    }
}

#[cfg(test)]
mod tests {
    use super::PoseGeneration;

    #[test]
    fn a_pose_is_stale_until_its_generation_is_recorded() {
        let mut g = PoseGeneration::default();
        assert_eq!(g.stale(), Some(1), "a fresh upload is not posed");
        g.posed(1);
        assert_eq!(g.stale(), None);
        g.moved();
        g.moved();
        assert_eq!(g.stale(), Some(3));
        // A frame recorded before the last move leaves the pose stale.
        g.posed(2);
        assert_eq!(g.stale(), Some(3));
        g.posed(3);
        // An older frame recorded late does not take the generation back.
        g.posed(2);
        assert_eq!((g.stale(), g.current()), (None, 3));
    }
}
