//! Plane geometry on `[f64; 2]` points: orientation, point in polygon,
//! segment intersection and distance, polygon overlap and distance.
//!
//! All predicates are on *closed* sets (a boundary point is inside, touching
//! segments intersect), which is the conservative choice for collision
//! checking. Polygons are slices of vertices in either orientation, closed
//! implicitly (the last vertex connects to the first), simple (no
//! self-intersections; [`is_simple`] checks it), convex or not.

/// A point `(x, y)` of the plane.
pub type Point = [f64; 2];

/// `a − b`.
#[inline]
fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1]]
}

/// Dot product `a·b`.
#[inline]
fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Cross product `a × b = a_x b_y − a_y b_x`.
#[inline]
fn cross(a: Point, b: Point) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Orientation of the triangle `(a, b, c)`: `(b − a) × (c − a)`, positive when
/// `c` is left of the directed line `a → b`, zero when collinear.
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    cross(sub(b, a), sub(c, a))
}

/// Signed area `½ Σ pᵢ × pᵢ₊₁` (positive for counter-clockwise polygons).
pub fn signed_area(poly: &[Point]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| cross(poly[i], poly[(i + 1) % n]))
        .sum::<f64>()
        * 0.5
}

/// `true` if `p` lies on the closed segment `[a, b]` (exact collinearity).
fn on_segment(a: Point, b: Point, p: Point) -> bool {
    orient(a, b, p) == 0.0
        && p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// `true` if the closed segments `[a, b]` and `[c, d]` share a point: the
/// standard test `orient(a,b,c)·orient(a,b,d) ≤ 0 ∧ orient(c,d,a)·orient(c,d,b) ≤ 0`
/// with the collinear cases resolved by bounding boxes.
pub fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let d1 = orient(a, b, c);
    let d2 = orient(a, b, d);
    let d3 = orient(c, d, a);
    let d4 = orient(c, d, b);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    on_segment(a, b, c) || on_segment(a, b, d) || on_segment(c, d, a) || on_segment(c, d, b)
}

/// Euclidean distance from `p` to the closed segment `[a, b]`:
/// `|p − (a + t(b − a))|` with `t = clamp((p − a)·(b − a)/|b − a|², 0, 1)`.
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    point_segment_distance2(p, a, b).sqrt()
}

/// The square of [`point_segment_distance`] (`sqrt` of it is that distance,
/// correctly rounded; squares compare without a root per pair).
fn point_segment_distance2(p: Point, a: Point, b: Point) -> f64 {
    let ab = sub(b, a);
    let ap = sub(p, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 {
        (dot(ap, ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (dx, dy) = (p[0] - (a[0] + t * ab[0]), p[1] - (a[1] + t * ab[1]));
    dx * dx + dy * dy
}

/// The square of the distance between two closed segments that do not
/// intersect (the least of the four endpoint-to-segment distances).
fn disjoint_segment_distance2(a: Point, b: Point, c: Point, d: Point) -> f64 {
    point_segment_distance2(a, c, d)
        .min(point_segment_distance2(b, c, d))
        .min(point_segment_distance2(c, a, b))
        .min(point_segment_distance2(d, a, b))
}

/// Distance between closed segments: `0` if they intersect, else the least
/// of the four endpoint-to-segment distances (the minimum of a distance
/// between two non-crossing segments is attained at an endpoint).
pub fn segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    disjoint_segment_distance2(a, b, c, d).sqrt()
}

/// `true` if `p` is in the closed polygon: on an edge, or inside by the
/// even–odd crossing rule (a ray to `+x`; each edge counts when it straddles
/// the ray's line half-open, `(y_i > y) ≠ (y_j > y)`).
pub fn point_in_polygon(p: Point, poly: &[Point]) -> bool {
    let n = poly.len();
    if n < 3 {
        return (0..n).any(|i| on_segment(poly[i], poly[(i + 1) % n], p));
    }
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[j], poly[i]);
        if on_segment(a, b, p) {
            return true;
        }
        if (b[1] > p[1]) != (a[1] > p[1]) {
            let x = b[0] + (p[1] - b[1]) * (a[0] - b[0]) / (a[1] - b[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Distance from `p` to the closed polygon: `0` inside, else the least
/// distance to an edge.
pub fn point_polygon_distance(p: Point, poly: &[Point]) -> f64 {
    if point_in_polygon(p, poly) {
        return 0.0;
    }
    edges(poly)
        .map(|(a, b)| point_segment_distance2(p, a, b))
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

/// The edges `(pᵢ, pᵢ₊₁)` of a polygon, the last closing to the first.
pub fn edges(poly: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    let n = poly.len();
    (0..n).map(move |i| (poly[i], poly[(i + 1) % n]))
}

/// Axis-aligned bounding box `[x_min, y_min, x_max, y_max]`.
pub fn bbox(poly: &[Point]) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in poly {
        b[0] = b[0].min(p[0]);
        b[1] = b[1].min(p[1]);
        b[2] = b[2].max(p[0]);
        b[3] = b[3].max(p[1]);
    }
    b
}

/// Distance between two boxes `[x_min, y_min, x_max, y_max]` (`0` if they
/// overlap), a lower bound of the distance between what they contain.
pub fn bbox_distance(a: [f64; 4], b: [f64; 4]) -> f64 {
    let dx = (b[0] - a[2]).max(a[0] - b[2]).max(0.0);
    let dy = (b[1] - a[3]).max(a[1] - b[3]).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

/// `true` if the closed polygons share a point: some pair of edges
/// intersects, or one polygon holds a vertex of the other (containment
/// without crossing edges).
pub fn polygons_overlap(a: &[Point], b: &[Point]) -> bool {
    if a.is_empty() || b.is_empty() {
        return false;
    }
    for (p, q) in edges(a) {
        for (r, s) in edges(b) {
            if segments_intersect(p, q, r, s) {
                return true;
            }
        }
    }
    point_in_polygon(a[0], b) || point_in_polygon(b[0], a)
}

/// Distance between closed polygons: `0` if they overlap, else the least
/// edge-to-edge distance.
pub fn polygon_distance(a: &[Point], b: &[Point]) -> f64 {
    if polygons_overlap(a, b) {
        return 0.0;
    }
    // No two edges intersect (else the polygons would overlap).
    let mut d2 = f64::INFINITY;
    for (p, q) in edges(a) {
        for (r, s) in edges(b) {
            d2 = d2.min(disjoint_segment_distance2(p, q, r, s));
        }
    }
    d2.sqrt()
}

/// `true` if the polygon has at least three vertices, all finite, a
/// non-zero area, and no two non-adjacent edges intersect (adjacent edges
/// may only share their common vertex).
///
/// The same predicate as [`is_simple_quadratic`], evaluated on the pairs of
/// edges whose bounding boxes share a cell of a uniform grid of about `4n`
/// cells over the polygon (a pair of closed segments that intersect has
/// overlapping boxes, so it shares a cell): `O(n)` pairs for polygons whose
/// edges are of similar length, `O(n²)` only when many long edges crowd the
/// same cells. Each pair is tested once, in the first cell of the
/// intersection of the two edges' cell ranges.
pub fn is_simple(poly: &[Point]) -> bool {
    let n = poly.len();
    if !simple_prelude(poly) {
        return false;
    }
    if n <= 64 {
        return is_simple_quadratic(poly);
    }
    let bb = bbox(poly);
    let (wx, wy) = (bb[2] - bb[0], bb[3] - bb[1]);
    let mean = edges(poly)
        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
        .sum::<f64>()
        / n as f64;
    let mut h = mean.max((wx * wy / (4 * n) as f64).sqrt());
    if !(h.is_finite() && h > 0.0) {
        h = wx.max(wy);
    }
    let nx = ((wx / h).floor() as usize + 1).clamp(1, 1 << 12);
    let ny = ((wy / h).floor() as usize + 1).clamp(1, 1 << 12);
    let cx = |v: f64| (((v - bb[0]) / h).floor().max(0.0) as usize).min(nx - 1);
    let cy = |v: f64| (((v - bb[1]) / h).floor().max(0.0) as usize).min(ny - 1);
    let range = |i: usize| {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        [
            cx(a[0].min(b[0])),
            cy(a[1].min(b[1])),
            cx(a[0].max(b[0])),
            cy(a[1].max(b[1])),
        ]
    };
    let ranges: Vec<[usize; 4]> = (0..n).map(range).collect();
    let mut count = vec![0usize; nx * ny + 1];
    for r in &ranges {
        for y in r[1]..=r[3] {
            for x in r[0]..=r[2] {
                count[y * nx + x + 1] += 1;
            }
        }
    }
    for c in 1..count.len() {
        count[c] += count[c - 1];
    }
    let mut fill = count.clone();
    let mut items = vec![0u32; count[nx * ny]];
    for (i, r) in ranges.iter().enumerate() {
        for y in r[1]..=r[3] {
            for x in r[0]..=r[2] {
                let c = y * nx + x;
                items[fill[c]] = i as u32;
                fill[c] += 1;
            }
        }
    }
    for y in 0..ny {
        for x in 0..nx {
            let c = y * nx + x;
            let cell = &items[count[c]..count[c + 1]];
            for (k, &e) in cell.iter().enumerate() {
                let (e, re) = (e as usize, ranges[e as usize]);
                for &f in &cell[k + 1..] {
                    let (f, rf) = (f as usize, ranges[f as usize]);
                    // Test the pair only in its first common cell.
                    if re[0].max(rf[0]) != x || re[1].max(rf[1]) != y {
                        continue;
                    }
                    let (i, j) = (e.min(f), e.max(f));
                    if j == i + 1 || (i == 0 && j == n - 1) {
                        continue;
                    }
                    let (a, b) = (poly[i], poly[(i + 1) % n]);
                    let (c, d) = (poly[j], poly[(j + 1) % n]);
                    if segments_intersect(a, b, c, d) {
                        return false;
                    }
                }
            }
        }
    }
    true
}

/// The checks of [`is_simple`] that are not about pairs of non-adjacent
/// edges: vertex count, finiteness, area, repeated consecutive vertices,
/// adjacent edges folding back onto each other.
fn simple_prelude(poly: &[Point]) -> bool {
    let n = poly.len();
    if n < 3 || poly.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return false;
    }
    if signed_area(poly).abs() <= 1e-12 * bbox_span(poly).powi(2) {
        return false;
    }
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        // Exact duplicate vertices make a zero-length edge.
        #[allow(clippy::float_cmp)]
        if a == b {
            return false;
        }
    }
    // Adjacent pairs (i, i + 1) and (0, n − 1): only the shared vertex may
    // be common (the argument order of the quadratic loop, kept exactly).
    let folds = |other_a: Point, shared: Point, other_b: Point| {
        orient(other_a, shared, other_b) == 0.0
            && dot(sub(other_a, shared), sub(other_b, shared)) > 0.0
    };
    for i in 0..n - 1 {
        if folds(poly[i], poly[i + 1], poly[(i + 2) % n]) {
            return false;
        }
    }
    !folds(poly[1], poly[0], poly[n - 1])
}

/// [`is_simple`] by the loop over all pairs of edges, `O(n²)`: the
/// reference the grid version is tested against.
pub fn is_simple_quadratic(poly: &[Point]) -> bool {
    let n = poly.len();
    if n < 3 || poly.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return false;
    }
    if signed_area(poly).abs() <= 1e-12 * bbox_span(poly).powi(2) {
        return false;
    }
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        // Exact duplicate vertices make a zero-length edge.
        #[allow(clippy::float_cmp)]
        if a == b {
            return false;
        }
        for j in i + 1..n {
            let (c, d) = (poly[j], poly[(j + 1) % n]);
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                // Only the shared vertex may be common: reject folding back.
                let (shared, other_a, other_b) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                if orient(other_a, shared, other_b) == 0.0
                    && dot(sub(other_a, shared), sub(other_b, shared)) > 0.0
                {
                    return false;
                }
            } else if segments_intersect(a, b, c, d) {
                return false;
            }
        }
    }
    true
}

fn bbox_span(poly: &[Point]) -> f64 {
    let b = bbox(poly);
    (b[2] - b[0]).max(b[3] - b[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_and_l_shape() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!(point_in_polygon([0.5, 0.5], &sq));
        assert!(point_in_polygon([1.0, 0.5], &sq)); // boundary is inside
        assert!(!point_in_polygon([1.5, 0.5], &sq));
        let l = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        assert!(!point_in_polygon([1.5, 1.5], &l)); // the notch
        assert!(is_simple(&l));
        assert!((point_polygon_distance([1.5, 1.5], &l) - 0.5).abs() < 1e-15);
        let bow = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        assert!(!is_simple(&bow));
        let far = [[3.0, 0.0], [4.0, 0.0], [4.0, 1.0]];
        assert!((polygon_distance(&sq, &far) - 2.0).abs() < 1e-15);
        let inner = [[0.2, 0.2], [0.4, 0.2], [0.3, 0.4]];
        assert!(polygons_overlap(&sq, &inner));
        assert!(polygons_overlap(&inner, &sq));
    }

    #[test]
    fn touching_segments_intersect() {
        assert!(segments_intersect(
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 0.0],
            [2.0, 5.0]
        ));
        assert!(segments_intersect(
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.0],
            [3.0, 0.0]
        ));
        assert!(!segments_intersect(
            [0.0, 0.0],
            [1.0, 0.0],
            [2.0, 0.0],
            [3.0, 0.0]
        ));
        assert!(
            (segment_distance([0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [2.0, -1.0]) - 1.0).abs() < 1e-15
        );
    }
}
