//! Kiln's graph language and compiler.

pub mod budget_text;
pub mod compile;
pub mod compose;
pub mod contained_read;
pub mod desc;
pub mod device_profile;
pub mod diagnostic;
pub mod features;
pub mod formats;
pub mod hash;
pub mod kinds;
pub mod lower;
pub mod plan;
pub mod report;
pub mod shapes;
pub mod source;
pub mod syntax;

pub use compile::scenes::validate_for_all_scenes;
pub use compile::schedule::ScheduleStrategy;
pub use compile::{CompileOptions, LimitsProfile, compile};
pub use compose::{
    FsLoader, GraphLoader, LoadOptions, load_graph, load_graph_with, parse_graph_text,
};
pub use diagnostic::{Diagnostic, Diagnostics, Severity};
pub use features::{SceneFeature, SceneFeatures};
pub use plan::Plan;
pub use source::Sources;

/// Parse and compile graph text in one call: the plan, or the diagnostics.
pub fn compile_text(
    name: &str,
    text: &str,
    options: &CompileOptions,
) -> (Option<Plan>, Diagnostics, Sources) {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let plan = parse_graph_text(name, text, &mut sources, &mut diags)
        .and_then(|desc| compile(&desc, options, &mut diags));
    diags.sort();
    (plan, diags, sources)
}
pub mod synthetic;
