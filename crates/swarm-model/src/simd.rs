//! Run-time selection of AVX2 code for the hot kernels (the relative block derivative here, the
//! integrators' kernels in `swarm-core`).
//!
//! The build targets baseline x86-64 (SSE2), so one binary or wheel runs on every x86-64
//! machine. Each kernel named with [`avx2_dispatch!`](crate::avx2_dispatch) is compiled twice, as baseline code and
//! with AVX2 enabled, and the AVX2 copy runs when the CPU has it. Both copies perform the same
//! IEEE operations in the same order (AVX2 without FMA: Rust never contracts `a * b + c`), so a
//! run gives bit-identical numbers whichever copy executes; the kernels' tests compare the two.
//!
//! This macro is the only `unsafe` of the crates that use it: calling a `#[target_feature]`
//! function is unsafe unless the CPU feature is known to be present, which the dispatch checks
//! first. Detecting the feature needs `std`; without it the baseline copy always runs.

/// True if the AVX2 copies of the kernels run on this CPU.
#[must_use]
pub fn avx2_available() -> bool {
    #[cfg(all(target_arch = "x86_64", feature = "std"))]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(all(target_arch = "x86_64", feature = "std")))]
    {
        false
    }
}

/// Defines `fn $name(args) -> ret` that runs `$portable(args)` compiled with AVX2 when the CPU
/// has it and as baseline code otherwise. `$portable` must be `#[inline(always)]` so that it is
/// compiled inside each copy.
#[macro_export]
macro_rules! avx2_dispatch {
    ($(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $portable:path;) => {
        $(#[$meta])*
        #[inline]
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn with_avx2($($arg: $ty),*) $(-> $ret)? {
                    $portable($($arg),*)
                }
                if $crate::simd::avx2_available() {
                    // SAFETY: the CPU supports AVX2, checked just above.
                    #[allow(unsafe_code)]
                    return unsafe { with_avx2($($arg),*) };
                }
            }
            $portable($($arg),*)
        }
    };
}
