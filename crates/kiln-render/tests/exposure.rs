//! The scene's metered exposure against the incident-light meter equation, computed by
//! kiln-reference in f64 from ISO 100 and the meter calibration C = 250.

use kiln_reference::exposure::{ev100_incident, exposure_from_ev100};
use kiln_render::scene_gpu::exposure_for;

#[test]
fn metered_exposure_follows_the_meter_equation() {
    for lux in [0.5f32, 10.0, 400.0, 1000.0, 20_000.0, 100_000.0, 150_000.0] {
        let want = exposure_from_ev100(ev100_incident(f64::from(lux)));
        let got = f64::from(exposure_for(Some(lux), None));
        assert!(
            (got / want - 1.0).abs() < 1e-5,
            "{lux} lux: {got} against {want}"
        );
    }
    // Without a sun: the brightest local light at 2 m, E = I / 4.
    let want = exposure_from_ev100(ev100_incident(400.0 / 4.0));
    let got = f64::from(exposure_for(None, Some(400.0)));
    assert!((got / want - 1.0).abs() < 1e-5);
    // Without any light: 1000 lux.
    let want = exposure_from_ev100(ev100_incident(1000.0));
    assert!((f64::from(exposure_for(None, None)) / want - 1.0).abs() < 1e-5);
    // A known-bad meter (C = 330 instead of 250) is caught by the bound above.
    let off = 1.0 / (1.2 * (100_000.0f64 * 100.0 / 330.0).log2().exp2());
    let right = f64::from(exposure_for(Some(100_000.0), None));
    assert!((right / off - 1.0).abs() > 1e-5);
}
