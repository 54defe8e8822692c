//! The scene's animation clock in the editor: where the animations stand, and whether they
//! play. Playing advances the clock by a frame's 1/60 s with each rendered frame (as the
//! view's time does), so a run is the same every time; it loops at the end of the longest
//! clip. Scrubbing sets the time directly. The pose is not part of the document: it is how
//! the scene is shown, not what is saved.

#[derive(Clone, Debug, Default, PartialEq)]
pub struct AnimationClock {
    pub time: f32,
    pub playing: bool,
    /// The time the loaded scene was last posed at; `None` when it must be posed again (a
    /// scene was loaded, or the clock moved).
    posed: Option<f32>,
}

/// The clock's step per rendered frame while playing.
pub const FRAME_SECONDS: f32 = 1.0 / 60.0;

impl AnimationClock {
    /// One rendered frame's worth of playing, looping within `duration`.
    pub fn advance(&mut self, duration: f32) {
        if !self.playing || duration <= 0.0 {
            return;
        }
        self.time += FRAME_SECONDS;
        if self.time > duration {
            self.time -= duration;
        }
    }

    /// Scrub to `time`, clamped to the animations' span.
    pub fn seek(&mut self, time: f32, duration: f32) {
        self.time = time.clamp(0.0, duration.max(0.0));
    }

    /// The time to pose the scene at, when it is not posed there yet.
    pub fn pending(&self) -> Option<f32> {
        (self.posed != Some(self.time)).then_some(self.time)
    }

    pub fn posed_at(&mut self, time: f32) {
        self.posed = Some(time);
    }

    /// A new scene was loaded: it stands in its file's pose until posed again.
    pub fn scene_replaced(&mut self) {
        self.posed = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn playing_advances_a_frame_at_a_time_and_loops() {
        let mut c = AnimationClock::default();
        c.advance(1.0);
        assert_eq!(c.time, 0.0, "paused: no change");
        c.playing = true;
        for _ in 0..30 {
            c.advance(1.0);
        }
        assert!((c.time - 0.5).abs() < 1e-5);
        for _ in 0..45 {
            c.advance(1.0);
        }
        assert!((c.time - 0.25).abs() < 1e-4, "looped: {}", c.time);
        c.seek(7.0, 1.0);
        assert_eq!(c.time, 1.0);
        assert_eq!(c.pending(), Some(1.0));
        c.posed_at(1.0);
        assert_eq!(c.pending(), None);
        c.scene_replaced();
        assert_eq!(c.pending(), Some(1.0));
    }
}
