//! `budgets: {"3840x2160": "512MiB", "1920x1080": Physical("160MiB")}`: each entry's key is
//! an output size, its value a byte string (a budget on `heap_bytes`) or `Heap("...")` /
//! `Physical("...")` naming the figure. Every malformed key or value is a `bad-budget`
//! error at its own text.

use super::Lowerer;
use crate::budget_text::{parse_bytes, parse_size};
use crate::desc::{BudgetDesc, BudgetMeasure};
use crate::diagnostic::Diagnostic;
use crate::source::Spanned;
use crate::syntax::{Value, ValueKind};

/// Each budget costs a compile per scene under `kiln validate`; more than this many is no
/// budget table but a way to make validation slow.
pub const MAX_BUDGETS: usize = 8;

const BYTES_HINT: &str = "a budget is a string like \"512MiB\": a whole number and `B`, `KiB`, \
                          `MiB` or `GiB`, at most 1 TiB";

impl Lowerer<'_> {
    pub(super) fn budgets(&mut self, v: &Value) -> Vec<BudgetDesc> {
        let entries = self.map_entries(v, "budgets");
        if entries.len() > MAX_BUDGETS {
            self.err(Diagnostic::error(
                "bad-budget",
                v.span,
                format!(
                    "{} budgets given; a graph may declare at most {MAX_BUDGETS}",
                    entries.len()
                ),
            ));
            return Vec::new();
        }
        let mut out: Vec<BudgetDesc> = Vec::new();
        for (key, value) in entries {
            let size = match parse_size(&key.value) {
                Ok(size) => Some(Spanned::new(size, key.span)),
                Err(e) => {
                    self.err(
                        Diagnostic::error("bad-budget", key.span, e)
                            .with_hint("a budget's key is the output size, e.g. \"3840x2160\""),
                    );
                    None
                }
            };
            let budget = self.budget_value(value);
            let (Some(size), Some((measure, bytes))) = (size, budget) else {
                continue;
            };
            if let Some(first) = out.iter().find(|b| b.size.value == size.value) {
                let (w, h) = size.value;
                self.err(
                    Diagnostic::error(
                        "duplicate",
                        size.span,
                        format!("size {w}x{h} has two budgets"),
                    )
                    .with_label(first.size.span, "first budgeted here"),
                );
                continue;
            }
            out.push(BudgetDesc {
                span: key.span.to(value.span),
                size,
                measure,
                bytes,
            });
        }
        out
    }

    /// `"512MiB"`, `Heap("512MiB")` or `Physical("512MiB")`.
    fn budget_value(&mut self, v: &Value) -> Option<(BudgetMeasure, Spanned<u64>)> {
        let (measure, text) = match &v.kind {
            ValueKind::Str(_) => (BudgetMeasure::Heap, v),
            ValueKind::Tuple {
                name: Some(n),
                items,
            } if items.len() == 1 && matches!(n.value.as_str(), "Heap" | "Physical") => {
                let measure = if n.value == "Heap" {
                    BudgetMeasure::Heap
                } else {
                    BudgetMeasure::Physical
                };
                (measure, &items[0])
            }
            _ => {
                self.err(
                    Diagnostic::error(
                        "bad-budget",
                        v.span,
                        format!("expected a budget, found {}", v.describe()),
                    )
                    .with_hint(
                        "write \"512MiB\" (heap bytes), Heap(\"512MiB\") or Physical(\"512MiB\")",
                    ),
                );
                return None;
            }
        };
        let ValueKind::Str(s) = &text.kind else {
            self.err(
                Diagnostic::error(
                    "bad-budget",
                    text.span,
                    format!("expected a byte string, found {}", text.describe()),
                )
                .with_hint(BYTES_HINT),
            );
            return None;
        };
        match parse_bytes(s) {
            Ok(bytes) => Some((measure, Spanned::new(bytes, text.span))),
            Err(e) => {
                self.err(Diagnostic::error("bad-budget", text.span, e).with_hint(BYTES_HINT));
                None
            }
        }
    }
}
