//! The input domain's caps: how large a file, an image, a polygon, a set of
//! obstacles and a world may be. Each is checked before the work it bounds
//! (a file's size from its metadata before it is read, an image's size
//! from its header before its pixels are decoded), and exceeding it is an
//! [`Error`] naming the field, the value and the cap.

use crate::error::Error;
use std::io::Read;
use std::path::Path;

/// Largest scenario file, in bytes (64 MiB).
pub const MAX_SCENARIO_BYTES: u64 = 64 << 20;
/// Largest map image or `map.yaml` file, in bytes (256 MiB: a 4096² 16-bit
/// P2 map in decimal is about 100 MiB).
pub const MAX_MAP_BYTES: u64 = 256 << 20;
/// Most vertices of one polygon.
pub const MAX_POLYGON_VERTICES: usize = 1 << 20;
/// Most obstacles of a world (explicit ones and a map's rectangles).
pub const MAX_OBSTACLES: usize = 1 << 20;
/// Largest world, in squares of the vehicle's size: `(w/s)·(h/s)` for the
/// bounds' width `w` and height `h` and the vehicle's smallest body
/// dimension `s` (a 1.8 m wide car: up to 18 km × 18 km). The planners'
/// grids are coarsened to a fixed number of cells; past this ratio a cell
/// would be thousands of vehicles wide.
pub const MAX_WORLD_SQUARES: f64 = 1e8;
/// Most cells of a world's distance field on a lattice set by
/// [`crate::World::set_field_grid`] (a 4096 × 4096 map at its pixel size;
/// 64 MiB of `f32`).
pub const MAX_FIELD_CELLS: usize = 1 << 24;

/// Reads a regular file of at most `cap` bytes: the size is checked from
/// the metadata first, so a device (`/dev/zero`), a FIFO or a directory
/// fails at once instead of reading without end or blocking.
pub fn read_file(path: &Path, cap: u64) -> Result<Vec<u8>, Error> {
    let io = |message: String| Error::Io {
        path: path.display().to_string(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(|e| io(e.to_string()))?;
    if !meta.is_file() {
        return Err(io(format!(
            "not a regular file ({})",
            if meta.is_dir() {
                "a directory"
            } else {
                "a device, FIFO or socket"
            }
        )));
    }
    if meta.len() > cap {
        return Err(io(format!(
            "{} bytes, above the cap of {cap} bytes",
            meta.len()
        )));
    }
    let file = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // The file may grow after the metadata was read: never past the cap.
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > cap {
        return Err(io(format!("more than the cap of {cap} bytes")));
    }
    Ok(bytes)
}
