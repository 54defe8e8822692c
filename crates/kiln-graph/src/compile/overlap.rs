//! Two independent stages at once, on large graphs.
//!
//! Several stages need only what an earlier stage made and not each other: `validate`
//! and `deps` both read the resolved graph, and heap placement needs only the lifetimes,
//! not the usages and physical reuse that follow them. On a graph of thousands of passes
//! each takes milliseconds, so the second runs on a scoped thread while the first runs on
//! the caller's. A thread costs tens of microseconds to start, more than small graphs
//! take to compile, so below `OVERLAP_MIN_PASSES` (or with one core, or with
//! `KILN_SERIAL_COMPILE=1` in the environment, to measure the difference) they run in
//! turn.
//! Either way each closure sees the same inputs and the results are combined in the same
//! order, so the plan and its diagnostics do not depend on which way they ran.

/// Graphs with fewer passes run every stage on the caller's thread.
pub const OVERLAP_MIN_PASSES: usize = 1024;

/// Runs `first` on this thread and `second` beside it when `passes` is large enough and
/// the machine has a second core; otherwise `first`, then `second`.
pub fn overlap<A, B>(
    passes: usize,
    first: impl FnOnce() -> A,
    second: impl FnOnce() -> B + Send,
) -> (A, B)
where
    B: Send,
{
    let serial = match forced_for_tests() {
        Some(serial) => serial,
        None => passes < OVERLAP_MIN_PASSES || !second_core() || serial_asked(),
    };
    if serial {
        let a = first();
        return (a, second());
    }
    std::thread::scope(|scope| {
        let beside = scope.spawn(second);
        let a = first();
        // A panic in `second` is a compiler bug; let it surface as one, as it would
        // have on this thread.
        let b = beside
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (a, b)
    })
}

/// `KILN_SERIAL_COMPILE=1`: every stage on the calling thread.
fn serial_asked() -> bool {
    static SERIAL: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *SERIAL.get_or_init(|| std::env::var_os("KILN_SERIAL_COMPILE").is_some_and(|v| v == "1"))
}

fn second_core() -> bool {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get())) > 1
}

#[cfg(test)]
thread_local! {
    /// Set by tests that compare a compile's overlapped stages with the same stages in
    /// turn: `Some(true)` runs them in turn, `Some(false)` overlaps them on any graph and
    /// any number of cores.
    static FORCED: std::cell::Cell<Option<bool>> = const { std::cell::Cell::new(None) };
}

#[cfg(test)]
fn forced_for_tests() -> Option<bool> {
    FORCED.with(std::cell::Cell::get)
}

#[cfg(not(test))]
fn forced_for_tests() -> Option<bool> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic::{Defect, Mix, SynthOptions, synth_graph};

    fn compile_both_ways(text: &str) -> [(Option<String>, Vec<String>); 2] {
        [false, true].map(|serial| {
            FORCED.with(|f| f.set(Some(serial)));
            // Unsorted, as the stages push them: the order must not depend on threads.
            let mut diags = crate::Diagnostics::default();
            let plan = crate::parse_graph_text(
                "s.graph.ron",
                text,
                &mut crate::Sources::new(),
                &mut diags,
            )
            .and_then(|desc| crate::compile(&desc, &crate::CompileOptions::default(), &mut diags));
            FORCED.with(|f| f.set(None));
            let diags = diags.items.iter().map(|d| format!("{d:?}")).collect();
            (plan.map(|p| p.to_json()), diags)
        })
    }

    #[test]
    fn both_results_come_back_whichever_way_they_ran() {
        for passes in [1, OVERLAP_MIN_PASSES] {
            // The heuristics' choice, whatever it is on this machine.
            let (a, b) = overlap(passes, || 2 + 2, || "four".len());
            assert_eq!((a, b), (4, 4));
        }
    }

    /// A frame of every mix, three times the passes that overlap.
    fn large_frame(defect: Defect, conditional_percent: u64) -> String {
        synth_graph(&SynthOptions {
            passes: 3 * OVERLAP_MIN_PASSES,
            seed: 3,
            defect,
            conditional_percent,
            mix: Mix::only("all").expect("a known mix"),
        })
        .text()
    }

    #[test]
    fn an_overlapped_compile_makes_the_plan_and_diagnostics_of_a_serial_one() {
        let text = large_frame(Defect::None, 10);
        let [overlapped, serial] = compile_both_ways(&text);
        assert!(overlapped.0.is_some(), "{:?}", overlapped.1.first());
        assert_eq!(overlapped, serial);

        // Unknown names in both halves of the pass list, which resolve on two threads,
        // and a read of nothing, which `deps` finds beside `validate`: the same errors
        // in the same order.
        let first = text.find("reads: {\"r").expect("a read") + "reads: {\"".len();
        let last = text.rfind("reads: {\"r").expect("a read") + "reads: {\"".len();
        let mut broken = text.clone();
        broken.insert_str(last, "typo_");
        broken.insert_str(first, "typo_");
        let [overlapped, serial] = compile_both_ways(&broken);
        assert!(overlapped.0.is_none());
        assert!(overlapped.1.len() >= 2, "{:?}", overlapped.1);
        assert_eq!(overlapped, serial);
        let [overlapped, serial] = compile_both_ways(&large_frame(Defect::ReadNeverWritten, 0));
        assert!(
            overlapped.1.iter().any(|d| d.contains("never-written")),
            "{:?}",
            overlapped.1
        );
        assert_eq!(overlapped, serial);
    }
}
