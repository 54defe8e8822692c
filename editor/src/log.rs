//! The editor's log: reloads, saves, errors. Kept in memory; the Log panel shows it.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Info,
    Warning,
    Error,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// Seconds since the editor started.
    pub time: f64,
    pub level: Level,
    pub text: String,
}

#[derive(Default)]
pub struct Log {
    pub entries: Vec<Entry>,
}

/// Older entries are dropped past this many.
const KEPT: usize = 2000;

impl Log {
    pub fn push(&mut self, time: f64, level: Level, text: impl Into<String>) {
        let text = text.into();
        // A failing file reports the same error every frame it is compiled; once is enough.
        if self
            .entries
            .last()
            .is_some_and(|e| e.level == level && e.text == text)
        {
            return;
        }
        self.entries.push(Entry { time, level, text });
        if self.entries.len() > KEPT {
            self.entries.drain(..self.entries.len() - KEPT);
        }
    }

    pub fn last_error(&self) -> Option<&Entry> {
        self.entries.iter().rev().find(|e| e.level == Level::Error)
    }
}
