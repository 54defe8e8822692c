#![no_main]

//! Parse + compile arbitrary graph text, then render every output form.

use kiln_graph::report::{plan_to_dot, plan_to_text, render_diagnostics, DiagnosticFormat};
use kiln_graph::{compile_text, CompileOptions};
use libfuzzer_sys::fuzz_target;

fn run(text: &str) {
    let (plan, diags, sources) = compile_text("fuzz.graph.ron", text, &CompileOptions::default());
    let _ = render_diagnostics(&diags.items, &sources, DiagnosticFormat::Human);
    if let Some(plan) = plan {
        let _ = plan_to_text(&plan);
        let _ = plan_to_dot(&plan);
        let _ = plan.to_json();
    }
}

fuzz_target!(|data: &[u8]| {
    match std::str::from_utf8(data) {
        Ok(text) => run(text),
        Err(_) => run(&String::from_utf8_lossy(data)),
    }
});
