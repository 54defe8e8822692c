//! `CompileOptions::capture`: a captured texture can be copied from and keeps what its
//! writers leave, while its lifetime and its sharing stay those of the plan without it;
//! `read_back` of the same texture lengthens its lifetime, and so ends its sharing.

use kiln_graph::plan::{Plan, PlannedResource, Store};
use kiln_graph::{CompileOptions, compile_text};

// "a" (steps 0-1) and "b" (steps 2-3) have one descriptor and disjoint lifetimes: they
// share a texture. "d" is written and never read: discarded, a transient attachment.
const GRAPH: &str = r#"Graph(name: "c", output: "out", resources: {
        "a": Texture(format: Rgba16Float), "m": Texture(format: R8Unorm),
        "b": Texture(format: Rgba16Float), "d": Texture(format: Depth32Float),
        "out": Texture(format: Rgba8Unorm),
    }, passes: [
        Pass(name: "pa", kind: "forward_pbr", writes: {"a": Color(DontCare), "d": Depth(Clear(0.0))}),
        Pass(name: "pm", kind: "fullscreen", shader: "m.wgsl", reads: {"a": Sampled}, writes: {"m": Color(DontCare)}),
        Pass(name: "pb", kind: "fullscreen", shader: "b.wgsl", reads: {"m": Sampled}, writes: {"b": Color(DontCare)}),
        Pass(name: "po", kind: "fullscreen", shader: "o.wgsl", reads: {"b": Sampled}, writes: {"out": Color(DontCare)}),
    ])"#;

fn plan(read_back: &[&str], capture: &[&str]) -> (Plan, Vec<String>) {
    let options = CompileOptions {
        read_back: read_back.iter().map(|s| s.to_string()).collect(),
        capture: capture.iter().map(|s| s.to_string()).collect(),
        ..CompileOptions::default()
    };
    let (plan, diags, _) = compile_text("c.graph.ron", GRAPH, &options);
    assert!(!diags.has_errors(), "{:#?}", diags.items);
    let warnings = diags
        .items
        .iter()
        .filter(|d| d.code == "capture")
        .map(|d| d.message.clone())
        .collect();
    (plan.unwrap(), warnings)
}

fn resource<'p>(plan: &'p Plan, name: &str) -> &'p PlannedResource {
    plan.resources.iter().find(|r| &*r.name == name).unwrap()
}

fn copyable(plan: &Plan, name: &str) -> bool {
    resource(plan, name).usages.names().contains(&"COPY_SRC")
}

fn store_of(plan: &Plan, pass: &str, name: &str) -> Option<Store> {
    let pass = plan.passes.iter().find(|p| &*p.name == pass).unwrap();
    pass.accesses
        .iter()
        .find(|a| &*a.resource == name)
        .unwrap()
        .store
}

#[test]
fn a_capture_keeps_lifetimes_and_sharing() {
    let (plain, _) = plan(&[], &[]);
    assert_eq!(
        resource(&plain, "a").physical_slot,
        resource(&plain, "b").physical_slot
    );
    assert!(!copyable(&plain, "a") && !copyable(&plain, "d"));
    assert_eq!(store_of(&plain, "pa", "d"), Some(Store::Discard));
    assert!(resource(&plain, "d").transient_attachment);

    let (captured, warnings) = plan(&[], &["a", "d"]);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert!(copyable(&captured, "a") && copyable(&captured, "d"));
    assert_eq!(
        resource(&captured, "a").physical_slot,
        resource(&captured, "b").physical_slot,
        "the captured texture still shares its memory"
    );
    for name in ["a", "b", "d"] {
        assert_eq!(
            resource(&captured, name).lifetime,
            resource(&plain, name).lifetime
        );
    }
    assert_eq!(store_of(&captured, "pa", "d"), Some(Store::Store));
    assert!(!resource(&captured, "d").transient_attachment);
    assert_eq!(captured.passes, {
        // Only the discarded depth's store changed.
        let mut passes = plain.passes.clone();
        for a in &mut passes[0].accesses {
            if &*a.resource == "d" {
                a.store = Some(Store::Store);
            }
        }
        passes
    });

    // Read back instead, "a" lives to the end of the frame and shares nothing after.
    let (read, _) = plan(&["a"], &[]);
    assert_ne!(
        resource(&read, "a").lifetime,
        resource(&plain, "a").lifetime
    );
    assert_ne!(
        resource(&read, "a").physical_slot,
        resource(&read, "b").physical_slot
    );
}

#[test]
fn unknown_captures_are_warnings() {
    let (p, warnings) = plan(&[], &["nope", "a"]);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("no such resource"), "{warnings:?}");
    assert!(copyable(&p, "a"));
}
