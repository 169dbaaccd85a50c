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
