//! Sweeps of pass parameters: `PASS.PARAM=v1,v2,...`, several as a grid, and the Pareto
//! front of the points measured (the ones no other point beats in both time and error).

use crate::variant::ParamSetting;

/// One swept parameter and its values, from cheap to expensive: the last is the highest
/// setting, the one a sweep with no `--reference` measures errors against.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    pub pass: String,
    pub param: String,
    pub values: Vec<String>,
}

impl Sweep {
    pub fn parse(text: &str) -> Result<Sweep, String> {
        let bad = |why: &str| format!("--sweep `{text}`: {why}");
        let (target, values) = text
            .split_once('=')
            .ok_or_else(|| bad("expected PASS.PARAM=v1,v2,..."))?;
        let (pass, param) = target
            .split_once('.')
            .ok_or_else(|| bad("expected PASS.PARAM before `=`"))?;
        let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
        if pass.is_empty() || param.is_empty() || values.iter().any(String::is_empty) {
            return Err(bad("a pass, a parameter and values are all needed"));
        }
        // Values are written into the variant graph as they are given: only literals that
        // cannot end the text they sit in are taken.
        if let Some(v) = values.iter().find(|v| {
            !v.chars()
                .all(|c| c.is_ascii_alphanumeric() || "+-._()".contains(c))
        }) {
            return Err(bad(&format!(
                "`{v}` is not a number, a bool or a `U32(n)` literal"
            )));
        }
        Ok(Sweep {
            pass: pass.to_string(),
            param: param.to_string(),
            values,
        })
    }
}

/// Every combination of the sweeps' values, the first sweep varying slowest.
pub fn grid(sweeps: &[Sweep]) -> Vec<Vec<ParamSetting>> {
    let mut points: Vec<Vec<ParamSetting>> = vec![Vec::new()];
    for s in sweeps {
        points = points
            .into_iter()
            .flat_map(|p| {
                s.values.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push(ParamSetting {
                        pass: s.pass.clone(),
                        param: s.param.clone(),
                        value: v.clone(),
                    });
                    q
                })
            })
            .collect();
    }
    points
}

/// The highest setting of the grid: each sweep at its last value.
pub fn highest(sweeps: &[Sweep]) -> Vec<ParamSetting> {
    sweeps
        .iter()
        .map(|s| ParamSetting {
            pass: s.pass.clone(),
            param: s.param.clone(),
            value: s.values.last().cloned().unwrap_or_default(),
        })
        .collect()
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
        assert_eq!((g[1][0].value.as_str(), g[1][1].value.as_str()), ("1", "4"));
        assert_eq!(highest(&[a, b])[1].value, "4");
        for bad in [
            "gtao.slices",
            "slices=1",
            "gtao.=1",
            "gtao.slices=1,,2",
            "a.b=1}",
            "a.b=\"x\"",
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
