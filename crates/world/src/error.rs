//! The crate's error type.

/// Everything that can go wrong when building or loading a world.
/// Variants name the offending field or file and carry the values.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The scenario is not valid TOML or does not match the schema; the
    /// message names the key and the line.
    #[error("{path}: {message}")]
    Parse {
        /// The scenario file (or `<string>`).
        path: String,
        /// The TOML/serde message (key, line, column).
        message: String,
    },
    /// A field has a value outside its domain (non-finite, non-positive,
    /// a polygon that is not simple, inconsistent dimensions, …).
    #[error("invalid `{field}`: {reason}")]
    Invalid {
        /// Dotted path of the field, e.g. `obstacles[2].points`.
        field: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The start or goal footprint overlaps an obstacle or leaves the bounds.
    #[error("`{field}` pose collides: {what}")]
    Collides {
        /// `start` or `goal`.
        field: &'static str,
        /// What it hits (`obstacles[3]`, `the map`, `the bounds`).
        what: String,
    },
    /// A PGM image could not be decoded.
    #[error("PGM {path}: {reason}")]
    Pgm {
        /// The image file.
        path: String,
        /// What is wrong (magic, header, size, pixel data).
        reason: String,
    },
    /// A car pose or path could not be built (bad numbers).
    #[error(transparent)]
    Car(#[from] hitch_car::Error),
}
