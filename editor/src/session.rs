//! The editor without its window: the document and its files, undo, the compiled graph,
//! the live executor and scene, hot reload, save and autosave. The panels read and edit a
//! `Session`; tests drive one directly or through the real UI.

use crate::camera::ViewportCamera;
use crate::compiled::CompiledGraph;
use crate::document::{Document, DocumentFiles};
use crate::layout_file::NodeLayout;
use crate::live::Live;
use crate::log::{Level, Log};
use crate::profile_history::{FrameSample, ProfileHistory};
use crate::watch::{FileWatch, absolute};
use egui::util::undoer::Undoer;
use kiln_graph::SceneFeatures;
use kiln_render::{FrameView, Gpu};
use kiln_shader::ShaderLibrary;
use std::path::{Path, PathBuf};

/// What the inspector shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Selection {
    #[default]
    Nothing,
    Pass(String),
    Resource(String),
    Entity(usize),
}

/// A graph that is open but not shown: its text, layout and history wait here, unsaved
/// edits included, until it is switched back to.
pub struct OpenGraph {
    pub path: PathBuf,
    graph: String,
    saved_graph: String,
    layout: NodeLayout,
    saved_layout: NodeLayout,
    undo: Undoer<Document>,
}

/// Unsaved edits are written to the recovery file this often, in seconds.
const AUTOSAVE_SECONDS: f64 = 2.0;

/// What the current compile was made for: a change to any of these compiles again.
#[derive(Clone, Debug, PartialEq)]
struct CompileKey {
    graph: String,
    features: SceneFeatures,
    size: (u32, u32),
    /// Bumped when a file the graph reads (a base, a shader) changes on disk.
    files_generation: u64,
    captures: Vec<String>,
}

pub struct Session {
    pub files: DocumentFiles,
    pub doc: Document,
    /// The document as it is on disk: what the last load or save saw.
    pub saved: Document,
    pub undo: Undoer<Document>,
    pub library: ShaderLibrary,
    /// The folder generic passes' shaders are found in.
    pub shader_root: PathBuf,
    /// The current text compiled; it may have errors while the last good plan runs.
    pub compiled: Option<CompiledGraph>,
    compiled_for: Option<CompileKey>,
    files_generation: u64,
    /// The scene text that is loaded on the GPU, and the error of a newer one that failed.
    scene_loaded: Option<Option<String>>,
    scene_loading: Option<crate::scene_load::SceneLoad>,
    pub scene_error: Option<String>,
    /// The error of the last re-plan, when the running plan is an older one.
    pub plan_error: Option<String>,
    pub live: Live,
    pub camera: ViewportCamera,
    pub camera_set: bool,
    /// The viewport's size in pixels: the size plans are compiled for.
    pub size: (u32, u32),
    pub log: Log,
    pub profile: ProfileHistory,
    pub selection: Selection,
    /// Where each loaded entity is in the scene text (`None` for what a model brought),
    /// for the outliner and the inspector; made again when the text or the scene changes.
    pub entity_paths: Vec<Option<Vec<kiln_graph::syntax::Step>>>,
    entity_paths_for: Option<(Option<String>, usize)>,
    /// Resources the viewport shows instead of the output: copied right after their
    /// writer while shown, and only then.
    pub captures: Vec<String>,
    watch: Option<FileWatch>,
    /// Seconds since start, as the UI last gave it.
    pub now: f64,
    last_autosave: f64,
    /// Frames rendered so far.
    pub frames: u64,
    /// When set, steps follow the document but render no frame.
    pub paused: bool,
    /// Set when a save was asked for a graph that does not compile: the UI asks first.
    pub confirm_invalid_save: bool,
    /// A recovery file found at start, waiting for the user to take it or discard it.
    pub recovery_offer: Option<Document>,
    /// The other graphs opened beside the shown one, in the order they were opened.
    pub others: Vec<OpenGraph>,
    /// Where the scene's animations stand, and whether they play.
    pub animation: crate::animation_clock::AnimationClock,
}

impl Session {
    /// Open a graph and a scene. The files are read here; they must exist. A graph or
    /// scene that fails to compile or load still opens, with its error shown.
    pub fn open(gpu: Gpu, files: DocumentFiles, shaders: &Path) -> Result<Session, String> {
        let read =
            |p: &Path| std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()));
        let graph = read(&files.graph)?;
        let scene = if files.scene_is_text() {
            Some(read(&files.scene)?)
        } else if files.scene.exists() {
            None
        } else {
            return Err(format!("{}: no such file", files.scene.display()));
        };
        let mut log = Log::default();
        let layout = match NodeLayout::read(&files.layout()) {
            Ok(l) => l,
            Err(e) => {
                log.push(
                    0.0,
                    Level::Warning,
                    format!("layout not read, laid out afresh: {e}"),
                );
                NodeLayout::default()
            }
        };
        let doc = Document {
            graph,
            scene,
            layout,
        };
        let recovery_offer = match crate::recovery::read(&files) {
            Some(Ok(r)) if r != doc => Some(r),
            Some(Err(e)) => {
                log.push(0.0, Level::Warning, format!("recovery file not read: {e}"));
                None
            }
            _ => None,
        };
        let watch = match FileWatch::new() {
            Ok(w) => Some(w),
            Err(e) => {
                log.push(0.0, Level::Warning, e);
                None
            }
        };
        let mut session = Session {
            saved: doc.clone(),
            doc,
            files,
            undo: Undoer::default(),
            library: ShaderLibrary::new(shaders),
            shader_root: absolute(shaders),
            compiled: None,
            compiled_for: None,
            files_generation: 0,
            scene_loaded: None,
            scene_loading: None,
            scene_error: None,
            plan_error: None,
            live: Live::new(gpu),
            camera: ViewportCamera::from_world_from_view(glam::Mat4::IDENTITY, 5.0),
            camera_set: false,
            size: (640, 360),
            log,
            profile: ProfileHistory::default(),
            selection: Selection::Nothing,
            entity_paths: Vec::new(),
            entity_paths_for: None,
            captures: Vec::new(),
            watch,
            now: 0.0,
            last_autosave: 0.0,
            frames: 0,
            paused: false,
            confirm_invalid_save: false,
            recovery_offer,
            others: Vec::new(),
            animation: Default::default(),
        };
        session.log(
            Level::Info,
            format!(
                "opened {} on {} ({})",
                session.files.graph.display(),
                session.files.scene.display(),
                session.live.gpu.describe()
            ),
        );
        Ok(session)
    }

    /// Open another graph beside this one, on the same scene, to switch to.
    pub fn open_also(&mut self, path: &Path) -> Result<(), String> {
        if self.files.graph == path || self.others.iter().any(|o| o.path == path) {
            return Ok(());
        }
        let graph =
            std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let layout = NodeLayout::read(&crate::document::layout_path(path)).unwrap_or_default();
        self.others.push(OpenGraph {
            path: path.to_path_buf(),
            saved_graph: graph.clone(),
            graph,
            saved_layout: layout.clone(),
            layout,
            undo: Undoer::default(),
        });
        Ok(())
    }

    /// Every open graph: the shown one first.
    pub fn open_graphs(&self) -> Vec<PathBuf> {
        std::iter::once(self.files.graph.clone())
            .chain(self.others.iter().map(|o| o.path.clone()))
            .collect()
    }

    /// Show the next open graph (the one-key swap); the shown one goes to the back.
    pub fn switch_to_next_graph(&mut self) {
        if self.others.is_empty() {
            return;
        }
        let next = self.others.remove(0);
        self.autosave_now();
        let shown = OpenGraph {
            path: std::mem::replace(&mut self.files.graph, next.path.clone()),
            graph: std::mem::replace(&mut self.doc.graph, next.graph),
            saved_graph: std::mem::replace(&mut self.saved.graph, next.saved_graph),
            layout: std::mem::replace(&mut self.doc.layout, next.layout),
            saved_layout: std::mem::replace(&mut self.saved.layout, next.saved_layout),
            undo: std::mem::replace(&mut self.undo, next.undo),
        };
        self.others.push(shown);
        self.log(
            Level::Info,
            format!("showing {}", self.files.graph.display()),
        );
    }

    pub fn log(&mut self, level: Level, text: impl Into<String>) {
        self.log.push(self.now, level, text);
    }

    pub fn is_dirty(&self) -> bool {
        self.doc != self.saved
    }

    // ----- edits -----

    /// Replace the document with an edited one, as one step of undo.
    pub fn commit(&mut self, edited: Document) {
        if edited != self.doc {
            // The state before is the undo point; what follows (the rest of a drag) joins
            // this step until the next one.
            self.undo.add_undo(&self.doc);
            self.doc = edited;
        }
    }

    /// Apply an edit of the graph text; a failed edit is logged and changes nothing.
    pub fn edit_graph(&mut self, edit: impl FnOnce(&str) -> Result<String, String>) -> bool {
        match edit(&self.doc.graph) {
            Ok(text) => {
                let mut doc = self.doc.clone();
                doc.graph = text;
                self.commit(doc);
                true
            }
            Err(e) => {
                self.log(Level::Error, format!("edit refused: {e}"));
                false
            }
        }
    }

    /// Apply an edit of the graph text as part of the edit before it (the rest of a drag),
    /// with no undo step of its own.
    pub fn edit_graph_continuing(&mut self, edit: impl FnOnce(&str) -> Result<String, String>) {
        match edit(&self.doc.graph) {
            Ok(text) => self.doc.graph = text,
            Err(e) => self.log(Level::Error, format!("edit refused: {e}")),
        }
    }

    /// Apply an edit of the scene text.
    pub fn edit_scene_text(&mut self, edit: impl FnOnce(&str) -> Result<String, String>) -> bool {
        let Some(text) = &self.doc.scene else {
            self.log(
                Level::Error,
                "a glTF scene is shown, not edited; open a *.scene.ron to edit",
            );
            return false;
        };
        match edit(text) {
            Ok(text) => {
                let mut doc = self.doc.clone();
                doc.scene = Some(text);
                self.commit(doc);
                true
            }
            Err(e) => {
                self.log(Level::Error, format!("edit refused: {e}"));
                false
            }
        }
    }

    /// Edit an entity: its text, and in place the scene on the GPU when that is the scene
    /// of the text before the edit.
    pub fn edit_entity(&mut self, entity: usize, edit: crate::entity_edit::EntityEdit) {
        self.edit_entity_with(entity, edit, true);
    }

    /// The rest of a drag of an entity's value: no undo step of its own.
    pub fn edit_entity_continuing(&mut self, entity: usize, edit: crate::entity_edit::EntityEdit) {
        self.edit_entity_with(entity, edit, false);
    }

    fn edit_entity_with(
        &mut self,
        entity: usize,
        edit: crate::entity_edit::EntityEdit,
        undo_step: bool,
    ) {
        let Some(scene) = &self.live.scene else {
            return;
        };
        let Some(text) = self.doc.scene.clone() else {
            self.log(
                Level::Error,
                "a glTF scene is shown, not edited; open a *.scene.ron to edit",
            );
            return;
        };
        let Some(path) = crate::scene_text_edit::entity_paths(&text, scene)
            .get(entity)
            .cloned()
            .flatten()
        else {
            self.log(
                Level::Error,
                "this entity comes from a model and is not in the scene file",
            );
            return;
        };
        let is_sun = scene.entities[entity]
            .light
            .and_then(|l| scene.lights.get(l))
            .is_some_and(|l| matches!(l.kind, kiln_scene::LightKind::Directional { .. }));
        let before = self.doc.scene.clone();
        if undo_step {
            if !self.edit_scene_text(|t| edit.on_text(t, &path, is_sun)) {
                return;
            }
        } else {
            match edit.on_text(before.as_deref().unwrap_or_default(), &path, is_sun) {
                Ok(text) => self.doc.scene = Some(text),
                Err(e) => {
                    self.log(Level::Error, format!("edit refused: {e}"));
                    return;
                }
            }
        }
        if self.scene_loaded.as_ref() == Some(&before) {
            match self.live.edit_scene(|s| edit.on_scene(s, entity)) {
                Ok(_) => self.scene_loaded = Some(self.doc.scene.clone()),
                Err(e) => self.log(
                    Level::Warning,
                    format!("scene reloaded, the in-place edit failed: {e}"),
                ),
            }
        }
    }

    pub fn set_node_position(&mut self, pass: &str, at: [f32; 2], discrete: bool) {
        let mut doc = self.doc.clone();
        doc.layout.nodes.insert(pass.to_string(), at);
        if discrete {
            self.commit(doc);
        } else {
            // A drag: one undo step for the whole drag, recorded when it started.
            self.doc = doc;
        }
    }

    pub fn undo(&mut self) {
        if let Some(doc) = self.undo.undo(&self.doc).cloned() {
            self.doc = doc;
            self.log(Level::Info, "undo");
        }
    }

    pub fn redo(&mut self) {
        if let Some(doc) = self.undo.redo(&self.doc).cloned() {
            self.doc = doc;
            self.log(Level::Info, "redo");
        }
    }

    // ----- save -----

    /// Whether the graph text parses: a file that fails to parse is never written.
    pub fn graph_parses(&self) -> bool {
        kiln_graph::syntax::parse(&self.doc.graph, kiln_graph::source::FileId(0)).is_ok()
    }

    pub fn graph_compiles(&self) -> bool {
        self.compiled.as_ref().is_some_and(|c| c.plan.is_some())
    }

    /// Save what changed. A graph with errors is saved only when `even_invalid`; one that
    /// does not parse, never.
    pub fn save(&mut self, even_invalid: bool) -> Result<(), String> {
        if !self.graph_parses() {
            let e = "the graph does not parse, so it is not saved; fix it or undo".to_string();
            self.log(Level::Error, e.clone());
            return Err(e);
        }
        if !self.graph_compiles() && !even_invalid && self.doc.graph != self.saved.graph {
            self.confirm_invalid_save = true;
            return Err("the graph has errors: confirm to save it anyway".into());
        }
        self.confirm_invalid_save = false;
        let mut written = Vec::new();
        if self.doc.graph != self.saved.graph {
            crate::save::write_atomic(&self.files.graph, self.doc.graph.as_bytes())
                .map_err(|e| format!("{}: {e}", self.files.graph.display()))?;
            self.saved.graph = self.doc.graph.clone();
            written.push(self.files.graph.display().to_string());
        }
        if let Some(scene) = &self.doc.scene
            && self.doc.scene != self.saved.scene
        {
            crate::save::write_atomic(&self.files.scene, scene.as_bytes())
                .map_err(|e| format!("{}: {e}", self.files.scene.display()))?;
            self.saved.scene = self.doc.scene.clone();
            written.push(self.files.scene.display().to_string());
        }
        if self.doc.layout != self.saved.layout {
            let path = self.files.layout();
            crate::save::write_atomic(&path, self.doc.layout.to_text().as_bytes())
                .map_err(|e| format!("{}: {e}", path.display()))?;
            self.saved.layout = self.doc.layout.clone();
            written.push(path.display().to_string());
        }
        crate::recovery::discard(&self.files);
        if written.is_empty() {
            self.log(Level::Info, "nothing to save");
        } else {
            self.log(Level::Info, format!("saved {}", written.join(", ")));
        }
        Ok(())
    }

    /// Take the recovery file's document (one undo step back to what was on disk).
    pub fn recover(&mut self) {
        if let Some(doc) = self.recovery_offer.take() {
            self.commit(doc);
            self.log(
                Level::Info,
                "recovered the unsaved edits of the last session",
            );
        }
    }

    pub fn discard_recovery(&mut self) {
        self.recovery_offer = None;
        crate::recovery::discard(&self.files);
    }

    fn autosave(&mut self) {
        if self.now - self.last_autosave < AUTOSAVE_SECONDS || self.recovery_offer.is_some() {
            return;
        }
        self.last_autosave = self.now;
        if self.is_dirty()
            && let Err(e) = crate::recovery::write(&self.files, &self.doc)
        {
            self.log(Level::Warning, format!("autosave failed: {e}"));
        }
    }

    /// Write the recovery file now (before a panic unwinds, on close with unsaved edits).
    pub fn autosave_now(&mut self) {
        if self.is_dirty() {
            let _ = crate::recovery::write(&self.files, &self.doc);
        }
    }

    // ----- reload -----

    /// Files whose change means a reload or a new compile.
    fn watched_files(&self) -> Vec<PathBuf> {
        let mut files = vec![self.files.graph.clone(), self.files.scene.clone()];
        if let Some(c) = &self.compiled {
            files.extend(c.files());
        }
        files.extend(self.scene_files().iter().cloned());
        files
    }

    /// The files the loaded scene was built from besides its own: models, their buffers
    /// and images, textures, the environment map.
    fn scene_files(&self) -> &[PathBuf] {
        self.live.scene.as_ref().map_or(&[], |s| &s.files)
    }

    fn follow_files(&mut self) {
        let files = self.watched_files();
        let Some(watch) = &mut self.watch else { return };
        let mut problems = watch.follow(&files);
        problems.extend(watch.follow_tree(&self.shader_root));
        let changed = watch.changed();
        for p in problems {
            self.log(Level::Warning, p);
        }
        if !changed.is_empty() {
            self.files_changed(&changed.into_iter().collect::<Vec<_>>());
        }
    }

    /// React to files changed on disk: the graph and scene are reloaded (unless they hold
    /// unsaved edits, which are kept), bases and shaders compile again. The editor's own
    /// saves change nothing, since the file then holds what the document saved.
    pub fn files_changed(&mut self, changed: &[PathBuf]) {
        let is = |a: &Path, b: &Path| absolute(a) == absolute(b);
        let mut others = false;
        for path in changed {
            if is(path, &self.files.graph) {
                self.reload_graph();
            } else if is(path, &self.files.scene) {
                self.reload_scene();
            } else if is(path, &self.files.layout()) || path.to_string_lossy().contains(".kiln-") {
                // Our own sidecar and temporary files.
            } else if self.scene_files().iter().any(|f| is(f, path)) {
                // The text is unchanged, so the scene is loaded again from it.
                self.scene_loaded = None;
                self.log(
                    Level::Info,
                    format!("{} changed: loading the scene again", path.display()),
                );
            } else if self.watched_files().iter().any(|f| is(f, path))
                || (absolute(path).starts_with(&self.shader_root)
                    && path.extension().is_some_and(|e| e == "wgsl"))
            {
                others = true;
            }
        }
        if others {
            self.library.reload();
            self.files_generation += 1;
            self.log(
                Level::Info,
                "a file the graph reads changed: compiling again",
            );
        }
    }

    fn reload_graph(&mut self) {
        let Ok(text) = std::fs::read_to_string(&self.files.graph) else {
            return;
        };
        if text == self.saved.graph {
            return;
        }
        if self.doc.graph != self.saved.graph {
            self.log(
                Level::Warning,
                format!(
                    "{} changed on disk while it has unsaved edits here; the edits are kept (save to overwrite, or undo them and it reloads)",
                    self.files.graph.display()
                ),
            );
            self.saved.graph = text;
            return;
        }
        let mut doc = self.doc.clone();
        doc.graph = text.clone();
        self.commit(doc);
        self.saved.graph = text;
        self.log(
            Level::Info,
            format!("reloaded {}", self.files.graph.display()),
        );
    }

    fn reload_scene(&mut self) {
        if !self.files.scene_is_text() {
            self.scene_loaded = None;
            return;
        }
        let Ok(text) = std::fs::read_to_string(&self.files.scene) else {
            return;
        };
        if Some(&text) == self.saved.scene.as_ref() {
            return;
        }
        if self.doc.scene != self.saved.scene {
            self.log(
                Level::Warning,
                format!(
                    "{} changed on disk while it has unsaved edits here; the edits are kept",
                    self.files.scene.display()
                ),
            );
            self.saved.scene = Some(text);
            return;
        }
        let mut doc = self.doc.clone();
        doc.scene = Some(text.clone());
        self.commit(doc);
        self.saved.scene = Some(text);
        self.log(
            Level::Info,
            format!("reloaded {}", self.files.scene.display()),
        );
    }

    // ----- the device -----

    /// Why the GPU device was lost, once it was.
    pub fn device_lost(&self) -> Option<String> {
        self.live.gpu.health.lost()
    }

    /// Go on on a new device after the old one was lost: the scene is uploaded and the
    /// graph compiled again there. The document, its undo history, the open graphs, the
    /// selection and the camera are the session's, not the device's, and are kept.
    pub fn move_to_device(&mut self, gpu: Gpu, why: &str) {
        self.live = Live::new(gpu);
        self.scene_loaded = None;
        self.scene_loading = None;
        self.compiled_for = None;
        self.log(
            Level::Warning,
            format!(
                "the GPU device was lost ({why}); working on a new one ({}), with the document and its undo history kept",
                self.live.gpu.describe()
            ),
        );
    }

    // ----- the frame -----

    /// Load the scene text when it changed. A scene that fails keeps the last good one.
    fn follow_scene(&mut self) {
        if let Some(pending) = &self.scene_loading {
            let Some(result) = pending.poll() else {
                return;
            };
            let pending = self.scene_loading.take().expect("checked above");
            self.scene_loaded = Some(pending.text);
            self.scene_loaded_in(result);
        }
        if self.scene_loaded.as_ref() == Some(&self.doc.scene) {
            return;
        }
        self.scene_loading = Some(crate::scene_load::SceneLoad::start(
            self.live.gpu.clone(),
            self.doc.scene.clone(),
            self.files.scene.clone(),
            self.now,
        ));
    }

    /// The scene being loaded, while one is: its progress, and seconds so far.
    pub fn scene_loading(&self) -> Option<(&kiln_scene::LoadProgress, f64)> {
        self.scene_loading
            .as_ref()
            .map(|l| (&l.progress, self.now - l.started))
    }

    fn scene_loaded_in(&mut self, loaded: Result<crate::scene_load::LoadedScene, String>) {
        match loaded {
            Ok(loaded) => {
                self.scene_error = None;
                self.animation.scene_replaced();
                if let Err(e) = self.live.set_uploaded_scene(loaded.scene, loaded.uploaded) {
                    self.log(
                        Level::Error,
                        format!("the scene's passes could not be made: {e}"),
                    );
                }
                // The first scene places the camera; later ones (a reload, a new device)
                // keep where the user put it.
                if !self.camera_set {
                    self.reset_camera();
                }
            }
            Err(text) => {
                self.log(Level::Error, text.clone());
                self.scene_error = Some(text);
            }
        }
    }

    fn follow_entity_paths(&mut self) {
        let entities = self.live.scene.as_ref().map_or(0, |s| s.entities.len());
        if self
            .entity_paths_for
            .as_ref()
            .is_some_and(|(text, n)| *text == self.doc.scene && *n == entities)
        {
            return;
        }
        let key = (self.doc.scene.clone(), entities);
        self.entity_paths = match (&self.doc.scene, &self.live.scene) {
            (Some(text), Some(scene)) => crate::scene_text_edit::entity_paths(text, scene),
            _ => Vec::new(),
        };
        self.entity_paths_for = Some(key);
    }

    /// The name of the resource the graph presents, when its text parses.
    pub fn output_name(&self) -> Option<&str> {
        let desc = self.compiled.as_ref()?.desc.as_ref()?;
        Some(desc.output.value.as_str())
    }

    /// Put the viewport camera at the scene's camera.
    pub fn reset_camera(&mut self) {
        let view = self.live.scene_view(self.size.0, self.size.1);
        let distance = self
            .live
            .scene
            .as_ref()
            .and_then(|s| s.world_bounds())
            .map(|b| b.center().distance(view.position()).max(1.0))
            .unwrap_or(5.0);
        self.camera = ViewportCamera::from_world_from_view(view.world_from_view, distance);
        self.camera_set = true;
    }

    pub fn features(&self) -> SceneFeatures {
        self.live
            .scene
            .as_ref()
            .map(|s| s.features())
            .unwrap_or_else(SceneFeatures::none)
    }

    /// Compile the graph text when it, the scene's features, the size or a file it reads
    /// changed, and run the plan when it compiled.
    fn follow_graph(&mut self) {
        // The first scene decides which passes run: wait for it rather than compile twice.
        if self.live.scene.is_none() && self.scene_loading.is_some() {
            return;
        }
        let features = self.features();
        // Compared in place: the texts are not copied on the frames where nothing changed.
        if self.compiled_for.as_ref().is_some_and(|k| {
            k.graph == self.doc.graph
                && k.features == features
                && k.size == self.size
                && k.files_generation == self.files_generation
                && k.captures == self.captures
        }) {
            return;
        }
        let key = CompileKey {
            graph: self.doc.graph.clone(),
            features,
            size: self.size,
            files_generation: self.files_generation,
            captures: self.captures.clone(),
        };
        let compiled = CompiledGraph::compile(
            &self.files.graph,
            &key.graph,
            key.features,
            key.size,
            &key.captures,
            &mut self.library,
        );
        self.compiled_for = Some(key);
        if let Some(first) = compiled.errors().next() {
            let text = format!(
                "{} ({} errors); the last good graph keeps running",
                compiled.describe(first),
                compiled.errors().count()
            );
            self.log(Level::Error, text);
        } else if let Some(plan) = compiled.plan.clone() {
            match self.live.set_plan(plan, compiled.shaders.clone()) {
                Ok(_) => {
                    self.plan_error = None;
                    for name in self.captures.clone() {
                        if let Err(e) = self.live.capture(&name) {
                            self.log(Level::Warning, format!("`{name}` cannot be shown: {e}"));
                        }
                    }
                }
                Err(e) => {
                    self.log(
                        Level::Error,
                        format!("{e}; the last good graph keeps running"),
                    );
                    self.plan_error = Some(e);
                }
            }
        }
        self.compiled = Some(compiled);
    }

    /// The view the next frame is rendered from: the viewport camera at the running plan's
    /// size.
    pub fn frame_view(&self) -> Option<FrameView> {
        let plan = self.live.plan()?;
        let mut view = self.live.scene_view(plan.width, plan.height);
        view.world_from_view = self.camera.world_from_view();
        view.frame_index = self.frames;
        // Time advances by frames, not by the clock, so that a frame is the same on every
        // run (tests and snapshots compare them).
        view.time = self.frames as f32 / 60.0;
        Some(view)
    }

    /// Bring everything up to date with the document and the files, before a frame:
    /// reload what changed on disk, load the scene, compile the graph and run its plan,
    /// record undo, autosave. `now` is seconds since start.
    pub fn follow(&mut self, now: f64) {
        self.now = now;
        self.follow_files();
        self.follow_scene();
        self.follow_graph();
        self.follow_entity_paths();
        self.undo.feed_state(now, &self.doc);
        self.autosave();
    }

    /// Pose the scene where the animation clock stands, when it is not posed there yet.
    fn follow_animation(&mut self) {
        let Some(time) = self.animation.pending() else {
            return;
        };
        match self.live.pose(time) {
            Ok(()) => self.animation.posed_at(time),
            Err(e) => {
                self.animation.playing = false;
                self.log(
                    Level::Error,
                    format!("the animation could not be posed: {e}"),
                );
            }
        }
    }

    /// One step of the editor: follow files, the scene and the graph, autosave, and render
    /// a frame. `now` is seconds since start.
    pub fn step(&mut self, now: f64, cpu_ms: f64) {
        self.follow(now);
        if self.paused {
            return;
        }
        self.follow_animation();
        let Some(view) = self.frame_view() else {
            return;
        };
        match self.live.render(&view) {
            Ok(times) => {
                self.frames += 1;
                self.animation.advance(self.live.animation_duration());
                self.profile.push(FrameSample {
                    cpu_ms,
                    passes: times
                        .passes
                        .iter()
                        .map(|(n, ms)| (n.to_string(), *ms))
                        .collect(),
                });
            }
            Err(e) => self.log(Level::Error, format!("frame failed: {e}")),
        }
    }
}
