//! SVG drawing (placeholder).
