//! Exposure from an incident-light meter: EV100 = log2(E S / C) for illuminance E (lux),
//! ISO S = 100 and the meter calibration C = 250 (ISO 2720's range for flat sensors is
//! 240 to 400), and a sensor saturating at 1.2 * 2^EV100 (the ISO 12232 saturation-based
//! speed with q = 0.65 and 78% headroom, as Lagarde and de Rousiers 2014 give it).

/// EV100 that an incident meter reads under `lux`.
pub fn ev100_incident(lux: f64) -> f64 {
    const ISO: f64 = 100.0;
    const CALIBRATION: f64 = 250.0;
    (lux * ISO / CALIBRATION).log2()
}

/// Scene-linear radiance times this is the pre-exposed value, 1.0 at saturation.
pub fn exposure_from_ev100(ev100: f64) -> f64 {
    1.0 / (1.2 * ev100.exp2())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sunny_sixteen() {
        // Full sun is about 100,000 lux: the sunny-16 rule gives EV100 15 (f/16 at 1/100 s),
        // and the meter reads a little above it.
        let ev = ev100_incident(100_000.0);
        assert!((ev - 15.2877).abs() < 1e-3, "{ev}");
        // Doubling the light adds one stop.
        assert!((ev100_incident(200_000.0) - ev - 1.0).abs() < 1e-12);
        assert!((exposure_from_ev100(0.0) - 1.0 / 1.2).abs() < 1e-15);
    }
}
