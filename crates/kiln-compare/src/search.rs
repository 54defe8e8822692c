//! The search `kiln tune` runs: the cheapest point of a grid whose error stays within a
//! budget, found by narrowing ranges (as XeGTAO's auto-tune does) rather than by measuring
//! the whole grid. Each round measures up to three values per parameter (the ends and the
//! middle of its range) in every combination, keeps the cheapest point within the budget,
//! and narrows every range to half its width around that point, until every range was
//! measured whole. Narrowing alone can stop one step off the budget's edge (the cheapest
//! point may trade one parameter down for another up), so the point found is then walked
//! along that edge: lower one parameter a step, raise another the least that brings the
//! error back within the budget, and keep the move when it is cheaper, until no move is.
//! The walk assumes what quality knobs are like: each parameter's error does not rise and
//! its cost does not fall as its index grows.

use std::collections::BTreeMap;

/// A point of the grid: an index into each parameter's values.
pub type Point = Vec<usize>;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measure {
    pub cost: f64,
    pub error: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Found {
    /// The cheapest point measured within the budget, if any was.
    pub best: Option<(Point, Measure)>,
    /// Every point measured, once each.
    pub measured: BTreeMap<Point, Measure>,
}

/// Search the grid of `sizes[k]` values per parameter for the cheapest point with
/// `error <= budget`. `measure` is asked each point at most once.
pub fn narrowing_search<E>(
    sizes: &[usize],
    budget: f64,
    mut measure: impl FnMut(&Point) -> Result<Measure, E>,
) -> Result<Found, E> {
    let mut ranges: Vec<(usize, usize)> = sizes.iter().map(|&n| (0, n.saturating_sub(1))).collect();
    let mut measured: BTreeMap<Point, Measure> = BTreeMap::new();
    let mut best: Option<(Point, Measure)> = None;
    loop {
        let samples: Vec<Vec<usize>> = ranges.iter().map(|&(lo, hi)| sample(lo, hi)).collect();
        for point in product(&samples) {
            let m = match measured.get(&point) {
                Some(m) => *m,
                None => {
                    let m = measure(&point)?;
                    measured.insert(point.clone(), m);
                    m
                }
            };
            let better = best.as_ref().is_none_or(|(_, b)| m.cost < b.cost);
            if m.error <= budget && better {
                best = Some((point, m));
            }
        }
        let whole = ranges.iter().all(|&(lo, hi)| hi - lo <= 2);
        let Some((center, _)) = &best else {
            // Nothing within the budget among the samples: the ranges cannot be narrowed
            // around anything.
            break;
        };
        if whole {
            break;
        }
        ranges = ranges
            .iter()
            .zip(center)
            .map(|(&(lo, hi), &c)| {
                let half = ((hi - lo) / 4).max(1);
                (c.saturating_sub(half).max(lo), (c + half).min(hi))
            })
            .collect();
    }
    if let Some(start) = best.clone() {
        best = Some(walk_the_edge(
            sizes,
            budget,
            start,
            &mut measured,
            &mut measure,
        )?);
    }
    Ok(Found { best, measured })
}

fn walk_the_edge<E>(
    sizes: &[usize],
    budget: f64,
    start: (Point, Measure),
    measured: &mut BTreeMap<Point, Measure>,
    measure: &mut impl FnMut(&Point) -> Result<Measure, E>,
) -> Result<(Point, Measure), E> {
    let mut at = |p: &Point, measured: &mut BTreeMap<Point, Measure>| -> Result<Measure, E> {
        if let Some(m) = measured.get(p) {
            return Ok(*m);
        }
        let m = measure(p)?;
        measured.insert(p.clone(), m);
        Ok(m)
    };
    let mut best = start;
    loop {
        let mut moved = false;
        'moves: for down in 0..sizes.len() {
            if best.0[down] == 0 {
                continue;
            }
            let mut lowered = best.0.clone();
            lowered[down] -= 1;
            // The step down alone, then with each other parameter raised the least that
            // brings the error back within the budget (raising it further only costs more).
            let m = at(&lowered, measured)?;
            if m.error <= budget && m.cost < best.1.cost {
                best = (lowered, m);
                moved = true;
                break 'moves;
            }
            for up in (0..sizes.len()).filter(|&u| u != down) {
                for value in lowered[up] + 1..sizes[up] {
                    let mut q = lowered.clone();
                    q[up] = value;
                    let m = at(&q, measured)?;
                    if m.error > budget {
                        continue;
                    }
                    if m.cost < best.1.cost {
                        best = (q, m);
                        moved = true;
                        break 'moves;
                    }
                    break;
                }
            }
        }
        if !moved {
            return Ok(best);
        }
    }
}

/// The ends and the middle of a range (all of it when it holds three values or fewer).
fn sample(lo: usize, hi: usize) -> Vec<usize> {
    let mut v = vec![lo, lo + (hi - lo) / 2, hi];
    v.dedup();
    v
}

fn product(axes: &[Vec<usize>]) -> Vec<Point> {
    let mut points: Vec<Point> = vec![Vec::new()];
    for axis in axes {
        points = points
            .into_iter()
            .flat_map(|p| {
                axis.iter().map(move |&i| {
                    let mut q = p.clone();
                    q.push(i);
                    q
                })
            })
            .collect();
    }
    points
}

/// The cheapest point of the whole grid within the budget: what the search is judged by.
pub fn full_grid_best<E>(
    sizes: &[usize],
    budget: f64,
    mut measure: impl FnMut(&Point) -> Result<Measure, E>,
) -> Result<Option<(Point, Measure)>, E> {
    let axes: Vec<Vec<usize>> = sizes.iter().map(|&n| (0..n).collect()).collect();
    let mut best: Option<(Point, Measure)> = None;
    for p in product(&axes) {
        let m = measure(&p)?;
        if m.error <= budget && best.as_ref().is_none_or(|(_, b)| m.cost < b.cost) {
            best = Some((p, m));
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    /// A synthetic cost-error surface like a quality knob's: cost grows with each index,
    /// error falls with it, and the two parameters trade off unevenly.
    fn surface(p: &Point) -> Result<Measure, Infallible> {
        let (a, b) = (p[0] as f64 + 1.0, p[1] as f64 + 1.0);
        Ok(Measure {
            cost: 3.0 * a + 1.0 * b + 0.2 * a * b,
            error: 0.8 / (a * a) + 0.3 / b,
        })
    }

    #[test]
    fn the_search_finds_the_full_grids_optimum_with_fewer_measurements() {
        let sizes = [16, 16];
        for budget in [0.05, 0.08, 0.12, 0.2, 0.4] {
            let expected = full_grid_best(&sizes, budget, surface).unwrap();
            let found = narrowing_search(&sizes, budget, surface).unwrap();
            eprintln!(
                "budget {budget}: {} of 256 points measured",
                found.measured.len()
            );
            assert_eq!(
                found.best.as_ref().map(|b| &b.0),
                expected.as_ref().map(|b| &b.0),
                "budget {budget}"
            );
            assert!(
                found.measured.len() < 16 * 16 / 3,
                "budget {budget}: {} of 256 points measured",
                found.measured.len()
            );
        }
    }

    #[test]
    fn a_budget_nothing_meets_finds_nothing() {
        let found = narrowing_search(&[4, 4], 0.0, surface).unwrap();
        assert!(found.best.is_none());
    }

    #[test]
    fn samples_are_the_ends_and_the_middle() {
        assert_eq!(sample(0, 15), vec![0, 7, 15]);
        assert_eq!(sample(3, 4), vec![3, 4]);
        assert_eq!(sample(2, 2), vec![2]);
    }
}
