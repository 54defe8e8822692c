//! `--fail-if` gates: `METRIC OP VALUE`, checked on every graph but the first (and, for
//! error metrics, on every graph with an error). `flip_mean>0.05` fails a graph whose mean
//! FLIP error passes 0.05; `ms>+10%` one whose median GPU total is more than 10% over the
//! first graph's.
//!
//! Metrics: `flip_mean`, `flip_median`, `flip_q3`, `flip_max`, `psnr` (dB; equal frames
//! are infinite), `rel_mse`, `max_steps` (8-bit steps), `ms` (median GPU total), `heap` and
//! `physical` (bytes). Operators: `>`, `>=`, `<`, `<=`. A value is a number, or for `ms`,
//! `heap` and `physical` a signed percentage of the first graph's value (`+10%`, `-5%`).

use crate::report::{Comparison, GraphReport};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Metric {
    FlipMean,
    FlipMedian,
    FlipQ3,
    FlipMax,
    Psnr,
    RelMse,
    MaxSteps,
    Ms,
    Heap,
    Physical,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    Greater,
    GreaterOrEqual,
    Less,
    LessOrEqual,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Threshold {
    Absolute(f64),
    /// Percent of the first graph's value, added to it.
    Relative(f64),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Gate {
    pub text: String,
    pub metric: Metric,
    pub op: Op,
    pub threshold: Threshold,
}

impl Metric {
    fn parse(s: &str) -> Option<Metric> {
        Some(match s {
            "flip_mean" => Metric::FlipMean,
            "flip_median" => Metric::FlipMedian,
            "flip_q3" => Metric::FlipQ3,
            "flip_max" => Metric::FlipMax,
            "psnr" => Metric::Psnr,
            "rel_mse" => Metric::RelMse,
            "max_steps" => Metric::MaxSteps,
            "ms" => Metric::Ms,
            "heap" => Metric::Heap,
            "physical" => Metric::Physical,
            _ => return None,
        })
    }

    fn relative_allowed(self) -> bool {
        matches!(self, Metric::Ms | Metric::Heap | Metric::Physical)
    }

    /// The graph's value; `None` where it has none (no error against itself, no timings).
    fn of(self, g: &GraphReport) -> Option<f64> {
        let e = g.error.as_ref();
        match self {
            Metric::FlipMean => e.map(|e| e.flip.mean),
            Metric::FlipMedian => e.map(|e| e.flip.median),
            Metric::FlipQ3 => e.map(|e| e.flip.q3),
            Metric::FlipMax => e.map(|e| e.flip.max),
            Metric::Psnr => e.map(|e| e.psnr_db.unwrap_or(f64::INFINITY)),
            Metric::RelMse => e.and_then(|e| e.rel_mse),
            Metric::MaxSteps => e.map(|e| e.max_steps as f64),
            Metric::Ms => g.total_ms(),
            Metric::Heap => Some(g.heap_bytes as f64),
            Metric::Physical => Some(g.physical_bytes as f64),
        }
    }
}

impl Gate {
    pub fn parse(text: &str) -> Result<Gate, String> {
        let bad = |why: &str| format!("--fail-if `{text}`: {why}");
        let at = text
            .find(['>', '<'])
            .ok_or_else(|| bad("no operator (>, >=, <, <=)"))?;
        let (name, rest) = text.split_at(at);
        let (op, value) = if let Some(v) = rest.strip_prefix(">=") {
            (Op::GreaterOrEqual, v)
        } else if let Some(v) = rest.strip_prefix("<=") {
            (Op::LessOrEqual, v)
        } else if let Some(v) = rest.strip_prefix('>') {
            (Op::Greater, v)
        } else {
            (Op::Less, &rest[1..])
        };
        let metric = Metric::parse(name.trim())
            .ok_or_else(|| bad(&format!("unknown metric `{}`", name.trim())))?;
        let value = value.trim();
        let number = |s: &str| -> Result<f64, String> {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("`{s}` is not a finite number")))
        };
        let threshold = if let Some(percent) = value.strip_suffix('%') {
            if !metric.relative_allowed() {
                return Err(bad(
                    "a percentage is allowed only for ms, heap and physical",
                ));
            }
            if !percent.starts_with(['+', '-']) {
                return Err(bad("a percentage is signed: +10% or -5%"));
            }
            Threshold::Relative(number(percent)?)
        } else {
            Threshold::Absolute(number(value)?)
        };
        Ok(Gate {
            text: text.to_string(),
            metric,
            op,
            threshold,
        })
    }

    /// The graphs this gate fails, each with why.
    pub fn failures(&self, c: &Comparison) -> Vec<String> {
        let Some(first) = c.graphs.first() else {
            return Vec::new();
        };
        let limit = match self.threshold {
            Threshold::Absolute(v) => Some(v),
            Threshold::Relative(p) => self.metric.of(first).map(|v| v * (1.0 + p / 100.0)),
        };
        let Some(limit) = limit else {
            return vec![format!(
                "`{}`: {} has no value to compare with",
                self.text, first.name
            )];
        };
        c.graphs
            .iter()
            .skip(1)
            .filter_map(|g| {
                let value = self.metric.of(g)?;
                let tripped = match self.op {
                    Op::Greater => value > limit,
                    Op::GreaterOrEqual => value >= limit,
                    Op::Less => value < limit,
                    Op::LessOrEqual => value <= limit,
                };
                tripped.then(|| format!("`{}`: {} is {value} (limit {limit})", self.text, g.name))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gates_parse_and_bad_ones_are_refused() {
        let g = Gate::parse("flip_mean>0.05").unwrap();
        assert_eq!(
            (g.metric, g.op, g.threshold),
            (Metric::FlipMean, Op::Greater, Threshold::Absolute(0.05))
        );
        let g = Gate::parse("ms >= +10%").unwrap();
        assert_eq!(
            (g.metric, g.op, g.threshold),
            (Metric::Ms, Op::GreaterOrEqual, Threshold::Relative(10.0))
        );
        let g = Gate::parse("psnr<30").unwrap();
        assert_eq!(g.op, Op::Less);
        for bad in [
            "flip_mean",
            "speed>1",
            "flip_mean>+5%",
            "ms>10%",
            "ms>x",
            "psnr<nan",
            "ms>inf",
        ] {
            assert!(Gate::parse(bad).is_err(), "{bad}");
        }
    }
}
