//! How often a shadow technique calls a pixel lit or shadowed against the ray-cast truth,
//! outside the penumbra band.

use super::Visibility;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Misclassified {
    /// Pixels with a surface, outside the band.
    pub compared: usize,
    /// Of those, the ones the technique calls the other way.
    pub wrong: usize,
}

impl Misclassified {
    /// `wrong / compared`; 0 when nothing was compared.
    pub fn fraction(&self) -> f64 {
        if self.compared == 0 {
            0.0
        } else {
            self.wrong as f64 / self.compared as f64
        }
    }
}

/// `lit[i]` is the technique's call for the pixel of `reference[i]`: whether the sun
/// reaches it. Pixels without a surface, or in the band, are not compared.
///
/// # Panics
/// When the two lists differ in length.
pub fn misclassified(reference: &[Option<Visibility>], lit: &[bool]) -> Misclassified {
    assert_eq!(reference.len(), lit.len(), "masks of different sizes");
    let mut m = Misclassified {
        compared: 0,
        wrong: 0,
    };
    for (truth, &lit) in reference.iter().zip(lit) {
        let truly_lit = match truth {
            Some(Visibility::Lit) => true,
            Some(Visibility::Shadowed) => false,
            Some(Visibility::Band) | None => continue,
        };
        m.compared += 1;
        m.wrong += usize::from(truly_lit != lit);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use Visibility::*;

    #[test]
    fn band_and_empty_pixels_are_not_counted() {
        let reference = [Some(Lit), Some(Shadowed), Some(Band), None, Some(Lit)];
        let m = misclassified(&reference, &[true, true, false, true, false]);
        assert_eq!(
            m,
            Misclassified {
                compared: 3,
                wrong: 2
            }
        );
        assert!((m.fraction() - 2.0 / 3.0).abs() < 1e-15);
    }
}
