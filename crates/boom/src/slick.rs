//! The oil slick in front of a boom: the `[slick]` section of a case, and how a retention
//! length carries from one slick's volume to another's.

use serde::{Deserialize, Serialize};
use sph::math::Real;

/// The oil slick: a layer of `thickness` and `length` lying on the water in front of the boom,
/// its rear edge `gap` in front of the float's front face. The oil is the case's `oil` fluid.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Slick {
    /// Layer thickness (m); represented by max(1, round(thickness / dp)) rows of particles.
    #[serde(default = "d_slick_thickness")]
    pub thickness: f64,
    /// Length along the tank (m).
    #[serde(default = "d_slick_length")]
    pub length: f64,
    /// Distance from the float's front face to the slick's rear edge (m).
    #[serde(default)]
    pub gap: f64,
    /// Oil particles closer than this many dp belong to one body of oil (retention length); a
    /// body is held against the boom within the kernel's reach 2h of it, or this if larger.
    #[serde(default = "d_cluster")]
    pub cluster_radius: f64,
    /// Escaped oil fraction (of the oil's mass) that counts as failure.
    #[serde(default = "d_threshold")]
    pub failure_threshold: f64,
}

fn d_slick_thickness() -> f64 {
    0.01
}
fn d_slick_length() -> f64 {
    2.0
}
fn d_cluster() -> f64 {
    2.0
}
fn d_threshold() -> f64 {
    0.01
}

/// A retention length `length` (m), measured or published for a slick of `volume_set` (m2 per
/// metre of boom), carried to a slick of `volume` of the same oil in the same current:
/// `length (volume / volume_set)^(2/3)` (m). The viscous-zone balance of a contained slick under a
/// uniform interfacial stress tau (Wilkinson 1973, J. Hydraulics Div. 99(5)),
/// d/dx(rho_o g Delta h^2 / 2) = tau with Delta = 1 - rho_o / rho_w, gives h^2 = 2 tau x /
/// (rho_o g Delta) from the slick's upstream edge, so V = (2/3) h(L) L and
/// L = (3 V / 2)^(2/3) (rho_o g Delta / (2 tau))^(1/3): at one stress the length goes as V^(2/3),
/// whatever the stress. Used to compare a run whose slick carries more oil than the reference's
/// (a layer thinner than dp is one row of particles) with that reference (docs/results.md).
pub fn volume_scaled_length(length: Real, volume: Real, volume_set: Real) -> Real {
    length * (volume / volume_set).powf(2.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The V^(2/3) law from the balance itself: for heavy oil (950 against 1000) under
    /// tau = 0.5 Pa, integrate h(x) = sqrt(2 tau x / (rho_o g Delta)) from the upstream edge and
    /// find by bisection the length that holds a volume; four times the oil (one row at
    /// dp = 0.04 m against the paper's 0.01 m layer) lengthens the slick by 4^(2/3) = 2.52.
    #[test]
    fn viscous_zone_length_goes_as_the_two_thirds_power_of_the_volume() {
        let k = 950.0 * 9.81 * (1.0 - 950.0 / 1000.0);
        let tau = 0.5;
        let held = |l: Real| -> Real {
            let n = 20_000;
            // Midpoint sum of h over [0, l]; h is sqrt(x)-singular at 0, so the error is O(n^-1.5).
            (0..n)
                .map(|i| (2.0 * tau * (i as Real + 0.5) * l / n as Real / k).sqrt())
                .sum::<Real>()
                * l
                / n as Real
        };
        let length_for = |v: Real| -> Real {
            let (mut lo, mut hi) = (0.0, 100.0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if held(mid) < v {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        let (l1, l4) = (length_for(0.02), length_for(0.08));
        let closed = (1.5 * 0.02 as Real).powf(2.0 / 3.0) * (k / (2.0 * tau)).powf(1.0 / 3.0);
        assert!((l1 / closed - 1.0).abs() < 1e-4, "{l1} against {closed}");
        let scaled = volume_scaled_length(l1, 0.08, 0.02);
        assert!((scaled / l4 - 1.0).abs() < 1e-4, "{scaled} against {l4}");
        assert!((scaled / l1 - 4.0f64.powf(2.0 / 3.0)).abs() < 1e-3);
    }
}
