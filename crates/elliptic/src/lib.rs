//! Jacobi elliptic functions and elliptic integrals (work in progress).
#![forbid(unsafe_code)]
