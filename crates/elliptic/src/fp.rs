//! Floating-point helpers.

/// a·b + c: fused (one rounding) where the target has FMA, otherwise the
/// plain expression. `f64::mul_add` without hardware FMA calls a software
/// routine that is tens of times slower, so the hot code uses this instead;
/// every formula that calls it is accurate either way (the accuracy tests run
/// on the default target, without FMA).
#[inline(always)]
pub(crate) fn madd(a: f64, b: f64, c: f64) -> f64 {
    #[cfg(target_feature = "fma")]
    {
        a.mul_add(b, c)
    }
    #[cfg(not(target_feature = "fma"))]
    {
        a * b + c
    }
}

/// 1.5·2⁵²: adding it to |x| < 2⁵¹ rounds x to an integer held in the low
/// mantissa bits (round to nearest, ties to even).
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// (round(x), (−1)^round(x)) without a call to `round` (which is a software
/// routine on the baseline x86-64 target). Ties may round either way, which
/// the argument reductions tolerate (both neighbours are valid there).
#[inline(always)]
pub(crate) fn round_parity(x: f64) -> (f64, f64) {
    if x.abs() < 2_251_799_813_685_248.0 {
        let b = x + ROUND_MAGIC;
        let n = b - ROUND_MAGIC;
        (n, if b.to_bits() & 1 == 0 { 1.0 } else { -1.0 })
    } else {
        // |x| ≥ 2⁵¹ is an even integer already (or not finite).
        (x.round(), 1.0)
    }
}
