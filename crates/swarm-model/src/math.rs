//! The elementary functions the models use: the host's math library with `std` (the same calls,
//! and so the same bits, as the engine has always made), `libm` without it.

macro_rules! unary {
    ($($(#[$m:meta])* $name:ident => $libm:ident;)*) => {$(
        $(#[$m])*
        #[inline(always)]
        pub(crate) fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            {
                x.$name()
            }
            #[cfg(not(feature = "std"))]
            {
                libm::$libm(x)
            }
        }
    )*};
}

unary! {
    /// Square root (correctly rounded either way).
    sqrt => sqrt;
    /// Sine.
    sin => sin;
    /// Cosine.
    cos => cos;
    /// Arctangent.
    atan => atan;
    /// Arccosine.
    acos => acos;
    /// e^x.
    exp => exp;
    /// Largest integer <= x.
    floor => floor;
    /// Natural logarithm.
    ln => log;
}

/// `x^y` for a real exponent.
#[inline(always)]
pub(crate) fn powf(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powf(y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::pow(x, y)
    }
}

/// `(sin x, cos x)`, as std's `sin_cos` computes it: the two functions, one after the other.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    (sin(x), cos(x))
}

/// Four-quadrant arctangent of `y / x`.
#[inline(always)]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        y.atan2(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan2(y, x)
    }
}

/// `x^n` for a small integer `n`.
#[inline(always)]
pub(crate) fn powi(x: f64, n: i32) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powi(n)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::pow(x, f64::from(n))
    }
}

/// The least non-negative remainder of `x / m` (std's `rem_euclid`).
#[inline(always)]
pub(crate) fn rem_euclid(x: f64, m: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.rem_euclid(m)
    }
    #[cfg(not(feature = "std"))]
    {
        // By the floor rather than libm's fmod, whose integer code keeps panics linked. Within
        // an ulp of std's result (exact when x / m is exact).
        let r = x - m * libm::floor(x / m);
        if r >= m.abs() {
            r - m.abs()
        } else if r < 0.0 {
            r + m.abs()
        } else {
            r
        }
    }
}

/// The complementary error function (libm's, with or without `std`: the host has none).
#[inline(always)]
pub(crate) fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}
