// The Henyey–Greenstein phase function, per steradian: (1 - g^2) / (4 pi (1 + g^2 -
// 2 g cos)^1.5), cos the cosine between the light's direction of travel and the scattered
// direction. 1 + g^2 - 2 g cos is written (1 - g)^2 + 2 g (1 - cos): near g = 1 and
// cos = 1 the textbook sum cancels in f32 (at g = 0.999 the peak's denominator, 1e-6, is 4
// ulps of 2), the rewritten one does not.
fn henyey_greenstein(cos_theta: f32, g: f32) -> f32 {
    let denom = (1.0 - g) * (1.0 - g) + 2.0 * g * (1.0 - cos_theta);
    return (1.0 - g) * (1.0 + g) / (4.0 * 3.14159265 * denom * sqrt(denom));
}
