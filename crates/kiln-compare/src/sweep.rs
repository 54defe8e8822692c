//! Sweeps of pass parameters: `PASS.PARAM=v1,v2,...`, several as a grid, and the Pareto
//! front of the points measured (the ones no other point beats in both time and error).

use crate::variant::{Setting, Target};

/// One swept axis: one target, or several linked (`shadows.cascades+@shadow_map.layers`)
/// that take the same value together, and its values from cheap to expensive: the last is
/// the highest setting, the one a sweep with no `--reference` measures errors against.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    pub targets: Vec<Target>,
    pub values: Vec<String>,
}

impl Sweep {
    /// `PASS.PARAM=v1,v2,...`, `@RESOURCE.FIELD=v1,...` (a field of the resource's
    /// declaration: `size`, `layers`, `slices`, `mips`, `format`), or targets joined by `+`.
    /// Values are graph literals; a comma inside parentheses belongs to the value
    /// (`@shadow_map.size=Fixed(1024, 1024),Fixed(2048, 2048)`). `scene:FIELD.FIELD=...`
    /// sets a field of the scene file, its values literals too. `graph=a.graph.ron,...`
    /// sweeps graph files, each of which extends the input; it is linked with nothing.
    pub fn parse(text: &str) -> Result<Sweep, String> {
        let bad = |why: &str| format!("--sweep `{text}`: {why}");
        let (targets, values) = text
            .split_once('=')
            .ok_or_else(|| bad("expected PASS.PARAM=v1,v2,..."))?;
        let targets = targets
            .split('+')
            .map(|t| {
                Target::parse(t.trim()).ok_or_else(|| {
                    bad(&format!(
                        "`{t}` is neither PASS.PARAM, @RESOURCE.FIELD, scene:FIELD nor graph"
                    ))
                })
            })
            .collect::<Result<Vec<Target>, String>>()?;
        if targets.contains(&Target::Graph) {
            if targets.len() > 1 {
                return Err(bad("`graph` is an axis of its own: link nothing to it"));
            }
            let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
            if values.iter().any(String::is_empty) {
                return Err(bad("an empty graph path"));
            }
            // Paths are written into the variant as string literals, escaped; a control
            // character has no business in one and would garble the messages that name it.
            if let Some(v) = values.iter().find(|v| v.chars().any(char::is_control)) {
                return Err(bad(&format!("{v:?} holds a control character")));
            }
            return Ok(Sweep { targets, values });
        }
        let values = split_top_level(values).ok_or_else(|| bad("unbalanced parentheses"))?;
        if values.iter().any(String::is_empty) {
            return Err(bad("an empty value"));
        }
        // Values are written into the variant graph as they are given: only characters of
        // numbers, names and tuples, which cannot end the text they sit in.
        if let Some(v) = values.iter().find(|v| {
            !v.chars()
                .all(|c| c.is_ascii_alphanumeric() || "+-._(), ".contains(c))
        }) {
            return Err(bad(&format!(
                "`{v}` is not a number, a name or a tuple literal"
            )));
        }
        Ok(Sweep { targets, values })
    }

    /// Whether this axis sweeps graph files (`graph=...`).
    pub fn is_graph(&self) -> bool {
        self.targets == [Target::Graph]
    }

    /// How the axis is named in tables: its targets joined by `+`.
    pub fn name(&self) -> String {
        let names: Vec<String> = self.targets.iter().map(Target::to_string).collect();
        names.join("+")
    }

    /// The settings of this axis at its `index`th value.
    pub fn at(&self, index: usize) -> Vec<Setting> {
        self.targets
            .iter()
            .map(|t| Setting {
                target: t.clone(),
                value: self.values[index].clone(),
            })
            .collect()
    }
}

/// Split at commas outside parentheses; `None` when they do not balance.
fn split_top_level(text: &str) -> Option<Vec<String>> {
    let mut values = Vec::new();
    let (mut depth, mut current) = (0i32, String::new());
    for c in text.chars() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            ',' if depth == 0 => {
                values.push(current.trim().to_string());
                current.clear();
                continue;
            }
            _ => {}
        }
        if depth < 0 {
            return None;
        }
        current.push(c);
    }
    if depth != 0 {
        return None;
    }
    values.push(current.trim().to_string());
    Some(values)
}

/// Every combination of the sweeps' values, the first sweep varying slowest: each point is
/// the index of its value on every axis.
pub fn grid(sweeps: &[Sweep]) -> Vec<Vec<usize>> {
    let mut points: Vec<Vec<usize>> = vec![Vec::new()];
    for s in sweeps {
        points = points
            .into_iter()
            .flat_map(|p| {
                (0..s.values.len()).map(move |i| {
                    let mut q = p.clone();
                    q.push(i);
                    q
                })
            })
            .collect();
    }
    points
}

/// The settings of a point of the grid.
pub fn settings_at(sweeps: &[Sweep], point: &[usize]) -> Vec<Setting> {
    sweeps
        .iter()
        .zip(point)
        .flat_map(|(s, &i)| s.at(i))
        .collect()
}

/// The highest setting of the grid: each sweep at its last value.
pub fn highest(sweeps: &[Sweep]) -> Vec<usize> {
    sweeps.iter().map(|s| s.values.len() - 1).collect()
}

/// Indices of the points on the Pareto front of (cost, error), both minimized: no other
/// point is at most as costly and at most as wrong, and better in one. Ascending cost.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| {
            let (c, e) = points[i];
            !points
                .iter()
                .any(|&(c2, e2)| c2 <= c && e2 <= e && (c2 < c || e2 < e))
        })
        .collect();
    front.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps_parse_and_make_a_grid() {
        let a = Sweep::parse("gtao.slices=1,2,3").unwrap();
        let b = Sweep::parse("gtao.steps=2, 4").unwrap();
        assert_eq!(a.values, ["1", "2", "3"]);
        let g = grid(&[a.clone(), b.clone()]);
        assert_eq!(g.len(), 6);
        assert_eq!(g[1], vec![0, 1]);
        let s = settings_at(&[a.clone(), b.clone()], &g[1]);
        assert_eq!((s[0].value.as_str(), s[1].value.as_str()), ("1", "4"));
        assert_eq!(highest(&[a, b]), vec![2, 1]);
        let linked = Sweep::parse("shadows.cascades+@shadow_map.layers=1,2,4").unwrap();
        assert_eq!(linked.name(), "shadows.cascades+@shadow_map.layers");
        assert_eq!(linked.at(2).len(), 2);
        let sizes = Sweep::parse("@shadow_map.size=Fixed(1024, 1024),Fixed(2048, 2048)").unwrap();
        assert_eq!(sizes.values, ["Fixed(1024, 1024)", "Fixed(2048, 2048)"]);
        let graphs = Sweep::parse("graph=docs/a (1).graph.ron, b.graph.ron").unwrap();
        assert!(graphs.is_graph());
        assert_eq!(graphs.values, ["docs/a (1).graph.ron", "b.graph.ron"]);
        let scene =
            Sweep::parse("scene:environment.prefilter_samples=8,(4, 8, 16, 16, 16)").unwrap();
        assert_eq!(scene.name(), "scene:environment.prefilter_samples");
        assert_eq!(scene.values, ["8", "(4, 8, 16, 16, 16)"]);
        assert!(!scene.is_graph() && !scene.targets[0].is_per_frame());
        for bad in [
            "gtao.slices",
            "slices=1",
            "gtao.=1",
            "gtao.slices=1,,2",
            "a.b=1}",
            "a.b=\"x\"",
            "@r.size=Fixed(1,2",
            "@r.size=1)",
            "a.b+c=1",
            "graph+gtao.slices=a.graph.ron",
            "graph=a.graph.ron,,b.graph.ron",
            "graph=a\u{1b}[2J.graph.ron",
            "scene:=1",
            "scene:environment..samples=1",
            "scene:environment.samples=[1, 2]",
        ] {
            assert!(Sweep::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_pareto_front_of_a_hand_made_set() {
        // (ms, error)
        let points = [
            (1.0, 0.50), // front: cheapest
            (2.0, 0.20), // front
            (2.5, 0.30), // beaten by (2.0, 0.20)
            (3.0, 0.20), // beaten: as wrong as (2.0, 0.20) and costlier
            (4.0, 0.05), // front
            (5.0, 0.05), // beaten by (4.0, 0.05)
            (6.0, 0.00), // front: exact
        ];
        assert_eq!(pareto_front(&points), vec![0, 1, 4, 6]);
        assert_eq!(pareto_front(&[]), Vec::<usize>::new());
        // Two equal points are both on it: neither is better in either.
        assert_eq!(pareto_front(&[(1.0, 1.0), (1.0, 1.0)]), vec![0, 1]);
    }
}
