//! Watching the files a document is made of (the graph and the bases it extends, the
//! shaders it uses, the scene and the models it loads) through notify's full debouncer.
//! Folders are watched rather than files, because an atomic save (ours, or an editor's)
//! replaces the file with a new one that a file watch would lose.

use notify::RecursiveMode;
use notify_debouncer_full::{DebounceEventResult, Debouncer, RecommendedCache, new_debouncer};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;

pub struct FileWatch {
    debouncer: Debouncer<notify::RecommendedWatcher, RecommendedCache>,
    events: Receiver<DebounceEventResult>,
    folders: BTreeSet<PathBuf>,
    trees: BTreeSet<PathBuf>,
}

impl FileWatch {
    pub fn new() -> Result<FileWatch, String> {
        let (send, events) = channel();
        let debouncer = new_debouncer(Duration::from_millis(150), None, send)
            .map_err(|e| format!("cannot watch files: {e}"))?;
        Ok(FileWatch {
            debouncer,
            events,
            folders: BTreeSet::new(),
            trees: BTreeSet::new(),
        })
    }

    /// Watch the folders these files are in (and stop watching folders no longer needed).
    pub fn follow(&mut self, files: &[PathBuf]) -> Vec<String> {
        let wanted: BTreeSet<PathBuf> = files
            .iter()
            .filter_map(|f| absolute(f).parent().map(Path::to_path_buf))
            .collect();
        let mut problems = Vec::new();
        for gone in self
            .folders
            .difference(&wanted)
            .cloned()
            .collect::<Vec<_>>()
        {
            let _ = self.debouncer.unwatch(&gone);
            self.folders.remove(&gone);
        }
        for folder in wanted {
            if self.folders.contains(&folder) {
                continue;
            }
            match self.debouncer.watch(&folder, RecursiveMode::NonRecursive) {
                Ok(()) => {
                    self.folders.insert(folder);
                }
                Err(e) => problems.push(format!("cannot watch {}: {e}", folder.display())),
            }
        }
        problems
    }

    /// Watch a folder and everything under it (the shader library: a shader's imports
    /// may be anywhere in it).
    pub fn follow_tree(&mut self, root: &Path) -> Option<String> {
        let root = absolute(root);
        if self.trees.contains(&root) {
            return None;
        }
        match self.debouncer.watch(&root, RecursiveMode::Recursive) {
            Ok(()) => {
                self.trees.insert(root);
                None
            }
            Err(e) => Some(format!("cannot watch {}: {e}", root.display())),
        }
    }

    /// The files that changed since the last call.
    pub fn changed(&self) -> BTreeSet<PathBuf> {
        let mut paths = BTreeSet::new();
        while let Ok(result) = self.events.try_recv() {
            if let Ok(events) = result {
                for e in events {
                    paths.extend(e.event.paths.iter().cloned());
                }
            }
        }
        paths
    }
}

pub fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}
