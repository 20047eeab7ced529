//! Events: a scalar function of the state whose zero crossings the driver locates on the dense
//! output, to a time tolerance.

/// Which zero crossings count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From negative to positive.
    Rising,
    /// From positive to negative.
    Falling,
    /// Both.
    Either,
}

impl Direction {
    /// True if going from `g0` to `g1` is a crossing in this direction. A crossing needs a
    /// strict sign change or a landing on zero from the right side; starting on zero is not one.
    pub fn crosses(self, g0: f64, g1: f64) -> bool {
        let rising = g0 < 0.0 && g1 >= 0.0;
        let falling = g0 > 0.0 && g1 <= 0.0;
        match self {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        }
    }
}

/// An event function `g(t, y)` and how to treat its zeros.
pub struct Event<'a> {
    /// The event function.
    pub g: &'a dyn Fn(f64, &[f64]) -> f64,
    /// Which crossings count.
    pub direction: Direction,
    /// Half-width of the bracket that locates the crossing [s].
    pub tol_s: f64,
}

pub use swarm_model::roots::brent_root;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions() {
        assert!(Direction::Rising.crosses(-1.0, 1.0));
        assert!(!Direction::Rising.crosses(1.0, -1.0));
        assert!(Direction::Falling.crosses(1.0, 0.0));
        assert!(!Direction::Either.crosses(0.0, 1.0));
    }
}
