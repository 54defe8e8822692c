//! How far a scene load has come, for a window that shows it while the load runs on a
//! thread of its own. The work is counted in units (a texture decoded, a model file read,
//! an environment map decoded); a loader says how many it expects as soon as it knows,
//! so the total can grow as files are opened (a model's images are known only once its
//! file is read). The fraction is that of the work known so far.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// Shared between the loading thread and the one that shows it; clones see one count.
#[derive(Clone, Debug, Default)]
pub struct LoadProgress {
    inner: Arc<Counts>,
}

#[derive(Debug, Default)]
struct Counts {
    expected: AtomicU64,
    done: AtomicU64,
    /// What the unit in work is about, for the label beside the bar.
    current: Mutex<String>,
}

impl LoadProgress {
    /// `units` more units of work are to come.
    pub fn expect(&self, units: u64) {
        self.inner.expected.fetch_add(units, Ordering::Relaxed);
    }

    /// The next unit begins: `what` names it.
    pub fn begin(&self, what: impl Into<String>) {
        *self.inner.current.lock().unwrap_or_else(|p| p.into_inner()) = what.into();
    }

    /// One unit is done.
    pub fn finish_one(&self) {
        self.inner.done.fetch_add(1, Ordering::Relaxed);
    }

    /// Units done and expected so far.
    pub fn counts(&self) -> (u64, u64) {
        let done = self.inner.done.load(Ordering::Relaxed);
        let expected = self.inner.expected.load(Ordering::Relaxed);
        (done, expected.max(done))
    }

    /// The part of the known work that is done, in 0..=1; `None` while nothing is
    /// expected yet.
    pub fn fraction(&self) -> Option<f32> {
        let (done, expected) = self.counts();
        (expected > 0).then(|| done as f32 / expected as f32)
    }

    /// What the unit in work is about.
    pub fn current(&self) -> String {
        self.inner
            .current
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fraction_is_of_the_work_known_so_far() {
        let p = LoadProgress::default();
        assert_eq!(p.fraction(), None);
        p.expect(4);
        p.finish_one();
        assert_eq!(p.fraction(), Some(0.25));
        // A model opened: its images join the work.
        p.expect(4);
        p.finish_one();
        assert_eq!(p.fraction(), Some(0.25));
        let seen = p.clone();
        for _ in 0..6 {
            p.finish_one();
        }
        assert_eq!(seen.fraction(), Some(1.0));
        // More done than announced never reads past 1.
        p.finish_one();
        assert_eq!(p.fraction(), Some(1.0));
    }
}
