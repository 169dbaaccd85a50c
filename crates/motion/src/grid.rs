//! The 8-connected grid shared by the searches on grids (the car's
//! holonomic A*, the trailer's distance field).

/// The 8-connected neighbours of cell `idx` of a row-major `nx × ny` grid
/// with cell size `h`, each with the Euclidean step to it (`h` or `h√2`).
pub(crate) fn grid_neighbours(
    idx: usize,
    nx: usize,
    ny: usize,
    h: f64,
) -> impl Iterator<Item = (usize, f64)> {
    const STEPS: [(i64, i64); 8] = [
        (1, 0),
        (-1, 0),
        (0, 1),
        (0, -1),
        (1, 1),
        (1, -1),
        (-1, 1),
        (-1, -1),
    ];
    let (i, j) = ((idx % nx) as i64, (idx / nx) as i64);
    STEPS.into_iter().filter_map(move |(di, dj)| {
        let (ni, nj) = (i + di, j + dj);
        if ni < 0 || nj < 0 || ni >= nx as i64 || nj >= ny as i64 {
            return None;
        }
        let step = if di != 0 && dj != 0 {
            h * std::f64::consts::SQRT_2
        } else {
            h
        };
        Some((nj as usize * nx + ni as usize, step))
    })
}
