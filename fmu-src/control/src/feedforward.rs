//! Feed-forward pre-compensator: the inverse of the open-loop angle-vs-temperature map.
//!
//! The paper builds it from "the expected system response at the operating points T° chosen
//! in Table I": we store those (T, φ) pairs and interpolate linearly between them, clamped to
//! the end points outside, so a reference beyond the finger's open-loop range asks for the
//! nearest temperature that can hold it.

use std::fmt;

/// Most points a map may hold; Table I has 8 heating points. Fixed so that looking up never
/// allocates and the map can live inside an FMU instance as plain data.
pub const MAX_POINTS: usize = 16;

/// Why a map could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum FeedForwardError {
    TooFewPoints(usize),
    TooManyPoints(usize),
    NotFinite {
        index: usize,
    },
    /// The angle must fall strictly as the temperature rises (heating lifts the finger).
    NotMonotonic {
        index: usize,
    },
}

impl fmt::Display for FeedForwardError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FeedForwardError::TooFewPoints(n) => {
                write!(f, "feed-forward map needs at least 2 points, got {n}")
            }
            FeedForwardError::TooManyPoints(n) => {
                write!(
                    f,
                    "feed-forward map holds at most {MAX_POINTS} points, got {n}"
                )
            }
            FeedForwardError::NotFinite { index } => {
                write!(f, "feed-forward point {index} is not finite")
            }
            FeedForwardError::NotMonotonic { index } => write!(
                f,
                "feed-forward point {index}: temperatures must rise and angles fall strictly"
            ),
        }
    }
}

impl std::error::Error for FeedForwardError {}

/// Temperature command that holds a given angle in open loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeedForward {
    /// wire temperatures, degC, rising
    temps: [f64; MAX_POINTS],
    /// open-loop angles below the horizontal at those temperatures, deg, falling
    angles: [f64; MAX_POINTS],
    len: usize,
}

impl FeedForward {
    /// Builds the inverse map from open-loop points `(T degC, φ deg)`, ordered by rising T.
    pub fn from_open_loop(points: &[(f64, f64)]) -> Result<FeedForward, FeedForwardError> {
        if points.len() < 2 {
            return Err(FeedForwardError::TooFewPoints(points.len()));
        }
        if points.len() > MAX_POINTS {
            return Err(FeedForwardError::TooManyPoints(points.len()));
        }
        let mut map = FeedForward {
            temps: [0.0; MAX_POINTS],
            angles: [0.0; MAX_POINTS],
            len: points.len(),
        };
        for (index, &(t, phi)) in points.iter().enumerate() {
            if !t.is_finite() || !phi.is_finite() {
                return Err(FeedForwardError::NotFinite { index });
            }
            if index > 0 && (t <= map.temps[index - 1] || phi >= map.angles[index - 1]) {
                return Err(FeedForwardError::NotMonotonic { index });
            }
            map.temps[index] = t;
            map.angles[index] = phi;
        }
        Ok(map)
    }

    /// The temperature, degC, whose open-loop angle is `phi_ref_deg`, clamped to the map.
    pub fn temperature_for(&self, phi_ref_deg: f64) -> f64 {
        let n = self.len;
        let (temps, angles) = (&self.temps[..n], &self.angles[..n]);
        if phi_ref_deg >= angles[0] {
            return temps[0];
        }
        if phi_ref_deg <= angles[n - 1] {
            return temps[n - 1];
        }
        // Angles fall with the index: find the segment [i, i+1] that brackets the reference.
        let i = angles.iter().rposition(|&a| a >= phi_ref_deg).unwrap_or(0);
        let w = (angles[i] - phi_ref_deg) / (angles[i] - angles[i + 1]);
        temps[i] + w * (temps[i + 1] - temps[i])
    }

    /// The `(T degC, φ deg)` points of the map.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.temps[..self.len]
            .iter()
            .copied()
            .zip(self.angles[..self.len].iter().copied())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> FeedForward {
        FeedForward::from_open_loop(&[(33.0, 20.0), (67.42, 15.15), (70.25, 10.6), (91.5, 5.0)])
            .expect("valid map")
    }

    #[test]
    fn interpolates_inside_and_clamps_outside() {
        let m = map();
        assert_eq!(m.temperature_for(20.0), 33.0);
        assert_eq!(m.temperature_for(32.0), 33.0);
        assert_eq!(m.temperature_for(5.0), 91.5);
        assert_eq!(m.temperature_for(-3.0), 91.5);
        assert_eq!(m.temperature_for(10.6), 70.25);
        let mid = m.temperature_for((15.15 + 10.6) / 2.0);
        assert!((mid - (67.42 + 70.25) / 2.0).abs() < 1e-12, "{mid}");
    }

    #[test]
    fn the_inverse_is_monotonic() {
        let m = map();
        let mut last = f64::NEG_INFINITY;
        for k in 0..=300 {
            let phi = 21.0 - 0.06 * k as f64;
            let t = m.temperature_for(phi);
            assert!(
                t >= last,
                "T must not fall as the reference rises the finger"
            );
            last = t;
        }
    }

    #[test]
    fn rejects_bad_maps() {
        assert_eq!(
            FeedForward::from_open_loop(&[(1.0, 2.0)]),
            Err(FeedForwardError::TooFewPoints(1))
        );
        assert_eq!(
            FeedForward::from_open_loop(&[(30.0, 20.0), (40.0, 21.0)]),
            Err(FeedForwardError::NotMonotonic { index: 1 })
        );
        assert_eq!(
            FeedForward::from_open_loop(&[(30.0, 20.0), (f64::NAN, 10.0)]),
            Err(FeedForwardError::NotFinite { index: 1 })
        );
        assert!(FeedForward::from_open_loop(&[(0.0, 0.0); MAX_POINTS + 1]).is_err());
    }
}
