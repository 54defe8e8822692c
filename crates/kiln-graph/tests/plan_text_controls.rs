//! The text and DOT plans print names from the graph; control characters in them (ESC,
//! NUL, BEL, a newline) are escaped, as diagnostics escape them, so a graph cannot clear
//! or recolour the terminal or forge a line of the plan.

use kiln_graph::report::{plan_to_dot, plan_to_text};
use kiln_graph::{CompileOptions, compile_text};

const HOSTILE: &str = r#"Graph(name: "g\u{1b}[2J", output: "ldr", resources: {
        "hdr\u{0}": Texture(format: Rgba16Float),
        "spare\u{7}": Texture(format: Rgba16Float),
        "ldr": Texture(format: Rgba8UnormSrgb),
    }, passes: [
        Pass(name: "draw\u{1b}]0;owned\u{7}", kind: "fullscreen", shader: "d\u{7}.wgsl",
             writes: {"hdr\u{0}": Color(DontCare)}),
        Pass(name: "tone\nbarrier forged: Undefined -> Sampled", kind: "fullscreen", shader: "t.wgsl",
             reads: {"hdr\u{0}": Sampled}, writes: {"ldr": Color(DontCare)}),
    ])"#;

fn outputs() -> [String; 2] {
    let (plan, diags, _) = compile_text("h.graph.ron", HOSTILE, &CompileOptions::default());
    assert!(!diags.has_errors(), "{:#?}", diags.items);
    let plan = plan.expect("compiles");
    // The names reach the plan as written.
    assert!(plan.passes.iter().any(|p| p.name.contains('\u{1b}')));
    [plan_to_text(&plan), plan_to_dot(&plan)]
}

#[test]
fn names_with_controls_are_escaped_in_the_text_and_dot_plans() {
    // DOT doubles the backslash of each escape inside its quoted strings.
    let [text, dot] = outputs();
    for out in [text.clone(), dot.replace("\\\\", "\\")] {
        let raw: Vec<char> = out
            .chars()
            .filter(|c| c.is_control() && *c != '\n')
            .collect();
        assert!(raw.is_empty(), "raw control characters {raw:?} in\n{out}");
        for escaped in ["g\\u{1b}[2J", "hdr\\u{0}", "draw\\u{1b}]0;owned\\u{7}"] {
            assert!(out.contains(escaped), "{escaped} missing from\n{out}");
        }
    }
    assert!(text.contains("d\\u{7}.wgsl"), "{text}");
    assert!(text.contains("spare\\u{7}"), "the unused list: {text}");
    // The newline in a pass name is escaped, so no line of the plan starts with the text
    // that followed it.
    assert!(text.contains("tone\\u{a}barrier forged"), "{text}");
    assert!(
        !text.lines().any(|l| l.starts_with("barrier forged")),
        "{text}"
    );
}
