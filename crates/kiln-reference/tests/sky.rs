//! The f64 sky reference (`kiln_reference::sky`): its quadrature against closed forms, its
//! convergence in the order of its rules, and the shape of the light it finds.

use glam::DVec3;
use kiln_reference::sky::air::Air;
use kiln_reference::sky::scattering::SkyReference;
use kiln_scene::atmosphere::Atmosphere;
use kiln_scene::environment::Sky;

fn air() -> Air {
    Air::of_atmosphere(&Atmosphere::of_sky(&Sky::default()))
}

fn camera(air: &Air, altitude: f64) -> DVec3 {
    DVec3::new(0.0, air.bottom_radius + altitude, 0.0)
}

/// A direction at `elevation` degrees above the horizon, `azimuth` degrees from +X.
fn towards(elevation: f64, azimuth: f64) -> DVec3 {
    let (e, a) = (elevation.to_radians(), azimuth.to_radians());
    DVec3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin())
}

/// Straight up, the optical depth has a closed form: each exponential integrates to
/// β H (e^(−h0/H) − e^(−top/H)), and the ozone tent to its area, β · half width.
#[test]
fn the_zenith_transmittance_matches_its_closed_form() {
    let air = air();
    let reference = SkyReference::new(air, 8);
    let h0 = 0.0;
    let top = air.thickness();
    let exponential = |beta: f64, h: f64| beta * h * ((-h0 / h).exp() - (-top / h).exp());
    let depth = DVec3::new(
        exponential(air.rayleigh_scattering.x, air.rayleigh_scale_height),
        exponential(air.rayleigh_scattering.y, air.rayleigh_scale_height),
        exponential(air.rayleigh_scattering.z, air.rayleigh_scale_height),
    ) + DVec3::splat(exponential(air.mie_extinction, air.mie_scale_height))
        + air.ozone_absorption * air.ozone_half_width;
    let want = (-depth).exp();
    let got = reference.sun_transmittance(camera(&air, h0), DVec3::Y);
    let error = ((got - want) / want).abs().max_element();
    assert!(
        error < 1e-9,
        "zenith transmittance {got} against {want}: {error:e}"
    );
}

/// The order the GPU tests use (8 nodes per piece) and twice it agree to these relative
/// tolerances, on the hard cases: a grazing view at sunset from the ground, twilight from
/// 10 km, noon straight down from 10 km (the ground). The multiple-scattering term, three
/// integrals deep, is checked on the grazing case alone, where it converges slowest (order 6
/// against 12 moves it by 4e-3, 8 against 16 by 4e-4): order 16 costs about 20 s.
#[test]
fn the_reference_converges_in_its_order() {
    let air = air();
    let (low, high) = (SkyReference::new(air, 8), SkyReference::new(air, 16));
    let relative =
        |x: DVec3, y: DVec3| ((x - y).abs() / y.abs().max(DVec3::splat(1e-30))).max_element();
    let sunset = (camera(&air, 0.0), towards(1.0, 10.0), towards(0.0, 0.0));
    let cases = [
        ("sunset, view 1 degree up, from 0 m", sunset),
        (
            "twilight, view 30 degrees up, from 10 km",
            (camera(&air, 10e3), towards(30.0, 0.0), towards(-2.0, 0.0)),
        ),
        (
            "noon, view straight down, from 10 km",
            (camera(&air, 10e3), -DVec3::Y, DVec3::Y),
        ),
    ];
    for (name, (c, view, sun)) in cases {
        let single = relative(low.single(c, view, sun), high.single(c, view, sun));
        let ground = relative(low.ground(c, view, sun), high.ground(c, view, sun));
        println!("{name}: single scattering moves by {single:.2e}, ground by {ground:.2e}");
        assert!(
            single < 1e-5,
            "{name}: single scattering moved by {single:e}"
        );
        assert!(ground < 1e-5, "{name}: the ground moved by {ground:e}");
    }
    let (c, view, sun) = sunset;
    let multiple = relative(low.multiple(c, view, sun), high.multiple(c, view, sun));
    println!("sunset: multiple scattering moves by {multiple:.2e}");
    assert!(multiple < 1e-3, "multiple scattering moved by {multiple:e}");
}

/// Twilight (the sun 2 degrees down) is lit high up and dark at the ground: no NaN, light
/// in the sky, single scattering only from what the planet does not shadow.
#[test]
fn twilight_is_dim_but_not_black() {
    let air = air();
    let reference = SkyReference::new(air, 6);
    let sun = towards(-2.0, 0.0);
    let c = camera(&air, 0.0);
    let towards_sun = reference.single(c, towards(5.0, 0.0), sun);
    let noon = reference.single(c, towards(5.0, 0.0), towards(60.0, 0.0));
    assert!(towards_sun.is_finite() && towards_sun.min_element() > 0.0);
    assert!(
        towards_sun.y < 0.1 * noon.y,
        "{towards_sun} against noon's {noon}"
    );
    // A point at the ground under a set sun is in the planet's shadow.
    assert_eq!(reference.sun_transmittance(c, sun), DVec3::ZERO);
}
