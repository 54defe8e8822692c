//! Errors between two AO buffers, as XeGTAO reports them against its ray-traced reference:
//! the mean squared error, plus the mean and 95th percentile of the absolute error. Pixels
//! where either buffer has no value (no surface) are left out.

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoError {
    pub mse: f64,
    pub mean_abs: f64,
    /// The smallest absolute error that at least 95% of the compared pixels stay within.
    pub p95_abs: f64,
    /// Pixels compared.
    pub pixels: usize,
}

/// # Panics
/// When the buffers differ in length or share no pixel with a value.
pub fn ao_error(estimate: &[Option<f64>], reference: &[Option<f64>]) -> AoError {
    assert_eq!(
        estimate.len(),
        reference.len(),
        "AO buffers of different sizes"
    );
    let mut abs: Vec<f64> = estimate
        .iter()
        .zip(reference)
        .filter_map(|(a, b)| Some((a.as_ref()? - b.as_ref()?).abs()))
        .collect();
    assert!(!abs.is_empty(), "no pixel has AO in both buffers");
    let n = abs.len() as f64;
    let mse = abs.iter().map(|e| e * e).sum::<f64>() / n;
    let mean_abs = abs.iter().sum::<f64>() / n;
    abs.sort_by(f64::total_cmp);
    let rank = ((0.95 * n).ceil() as usize).clamp(1, abs.len());
    AoError {
        mse,
        mean_abs,
        p95_abs: abs[rank - 1],
        pixels: abs.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_errors_of_known_buffers() {
        // Twenty pixels: nineteen off by 0.1, one by 1; one pixel without a surface.
        let mut estimate: Vec<Option<f64>> = vec![Some(0.6); 19];
        estimate.push(Some(0.0));
        estimate.push(None);
        let mut reference = vec![Some(0.5); 19];
        reference.push(Some(1.0));
        reference.push(Some(1.0));
        let e = ao_error(&estimate, &reference);
        assert_eq!(e.pixels, 20);
        assert!((e.mse - (19.0 * 0.01 + 1.0) / 20.0).abs() < 1e-12);
        assert!((e.mean_abs - (19.0 * 0.1 + 1.0) / 20.0).abs() < 1e-12);
        assert!((e.p95_abs - 0.1).abs() < 1e-12);
    }
}
