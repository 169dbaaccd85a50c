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
    let ab = sub(b, a);
    let ap = sub(p, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 {
        (dot(ap, ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * ab[0], a[1] + t * ab[1]];
    (p[0] - q[0]).hypot(p[1] - q[1])
}

/// Distance between closed segments: `0` if they intersect, else the least
/// of the four endpoint-to-segment distances (the minimum of a distance
/// between two non-crossing segments is attained at an endpoint).
pub fn segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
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
        .map(|(a, b)| point_segment_distance(p, a, b))
        .fold(f64::INFINITY, f64::min)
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
    dx.hypot(dy)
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
    let mut d = f64::INFINITY;
    for (p, q) in edges(a) {
        for (r, s) in edges(b) {
            d = d.min(segment_distance(p, q, r, s));
        }
    }
    d
}

/// `true` if the polygon has at least three vertices, all finite, a
/// non-zero area, and no two non-adjacent edges intersect (adjacent edges
/// may only share their common vertex).
pub fn is_simple(poly: &[Point]) -> bool {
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
