//! `kiln compile --budget 256MiB [--budget-measure physical] --size WxH [--size ...]`: every
//! plan compiled is held to `--budget` and to the graph's own `budgets:` entry for its
//! size, and each one over is an `over-budget` error (exit 1) that names the resources
//! alive at the peak.

use clap::ValueEnum;
use kiln_graph::compile::budget::{Budget, check};
use kiln_graph::desc::{BudgetMeasure, GraphDesc};
use kiln_graph::{CompileOptions, Diagnostics, Plan, compile};

#[derive(clap::Args)]
pub struct BudgetArgs {
    /// Fail (exit 1) when the plan at any `--size` needs more than this: a whole number and
    /// `B`, `KiB`, `MiB` or `GiB` (`256MiB`). The graph's own `budgets:` entry for a size
    /// is checked too, with or without this.
    #[arg(long, value_parser = parse_budget)]
    budget: Option<u64>,
    /// The figure `--budget` holds: `heap` (`memory.heap_bytes`, byte-offset placement) or
    /// `physical` (`memory.physical_bytes`, physical reuse).
    #[arg(long, value_enum, default_value = "heap")]
    budget_measure: MeasureArg,
}

#[derive(Clone, Copy, ValueEnum)]
enum MeasureArg {
    Heap,
    Physical,
}

fn parse_budget(s: &str) -> Result<u64, String> {
    kiln_graph::budget_text::parse_bytes(s)
}

/// The budgets of one `kiln compile`, and the sizes past the first it compiles at.
pub struct CompileBudget<'a> {
    pub args: &'a BudgetArgs,
    pub more_sizes: &'a [(u32, u32)],
}

impl CompileBudget<'_> {
    /// Holds `first` (the plan at the first `--size`) to the budgets, then compiles at each
    /// further size and holds those plans to them too. Diagnostics only a further size
    /// brings out say which size.
    pub fn check(
        &self,
        desc: &GraphDesc,
        first: &Plan,
        options: &CompileOptions,
        diags: &mut Diagnostics,
    ) {
        self.check_plan(desc, first, diags);
        for &(width, height) in self.more_sizes {
            let options = CompileOptions {
                width,
                height,
                ..options.clone()
            };
            let mut size_diags = Diagnostics::default();
            let plan = compile(desc, &options, &mut size_diags);
            // What every size reports (a warning about an unused resource) is said once.
            for mut d in size_diags.items {
                let known = diags
                    .items
                    .iter()
                    .any(|x| (x.code, &x.message, x.span) == (d.code, &d.message, d.span));
                if !known {
                    d.message = format!("{} (at {width}x{height})", d.message);
                    diags.push(d);
                }
            }
            if let Some(plan) = plan {
                self.check_plan(desc, &plan, diags);
            }
        }
    }

    fn check_plan(&self, desc: &GraphDesc, plan: &Plan, diags: &mut Diagnostics) {
        if let Some(bytes) = self.args.budget {
            let measure = match self.args.budget_measure {
                MeasureArg::Heap => BudgetMeasure::Heap,
                MeasureArg::Physical => BudgetMeasure::Physical,
            };
            let budget = Budget { bytes, measure };
            if let Some(d) = check(plan, budget, desc.head, "the `--budget`") {
                diags.push(d);
            }
        }
        for entry in desc
            .budgets
            .iter()
            .filter(|b| b.size.value == (plan.width, plan.height))
        {
            let budget = Budget {
                bytes: entry.bytes.value,
                measure: entry.measure,
            };
            if let Some(d) = check(plan, budget, entry.span, "the graph's budget") {
                diags.push(d);
            }
        }
    }
}
