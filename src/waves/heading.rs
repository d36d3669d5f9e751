//! Wave headings against the headings of a database: wrapping by whole turns and
//! whether a heading lies within the database's range (a database is interpolated
//! between its headings, never extrapolated).

use std::f64::consts::TAU;

/// Tolerance on a heading (rad) at the ends of a database's range.
const EDGE_RAD: f64 = 1e-9;

/// `heading` (rad) shifted by whole turns to the first value at or above `grid[0]`
/// (the grid sorted increasing, rad). A heading far away in turns takes one remainder
/// first (adding 2π to 1e20 no longer changes it); a heading that is not finite stays
/// as it is.
pub fn wrap_heading(heading: f64, grid: &[f64]) -> f64 {
    let lo = grid[0];
    let mut h = heading;
    if (h - lo).abs() > 100.0 * TAU {
        h = lo + (h - lo).rem_euclid(TAU);
    }
    // at most about 100 turns each way now; bounded, since a huge `lo` absorbs a turn
    for _ in 0..256 {
        if h < lo - 1e-12 {
            h += TAU;
        } else {
            break;
        }
    }
    for _ in 0..256 {
        if h - TAU >= lo - 1e-12 {
            h -= TAU;
        } else {
            break;
        }
    }
    h
}

/// Whether `heading` (rad) lies within the range of `grid` (sorted increasing, rad) up to
/// whole turns: between its first and its last heading, or on its only one.
pub fn heading_covered(heading: f64, grid: &[f64]) -> bool {
    if grid.is_empty() || !heading.is_finite() {
        return false;
    }
    let h = wrap_heading(heading, grid);
    let last = grid[grid.len() - 1];
    // within [first, last], or just below the first by a whole turn's round-off
    h <= last + EDGE_RAD || (h - TAU - grid[0]).abs() <= EDGE_RAD
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn headings_wrap_and_are_covered_only_within_the_grid() {
        let grid = [PI];
        assert_eq!(wrap_heading(PI, &grid), PI);
        assert_eq!(wrap_heading(-PI, &grid), PI);
        assert_eq!(wrap_heading(3.0 * PI, &grid), PI);
        // 1e20 rad: adding 2π no longer changes it, a loop of turns never ended
        let h = wrap_heading(1e20, &grid);
        assert!((PI - 1e-12..PI + TAU).contains(&h), "{h}");
        let h = wrap_heading(-1e300, &grid);
        assert!((PI - 1e-12..PI + TAU).contains(&h), "{h}");
        assert!(wrap_heading(f64::INFINITY, &grid).is_nan());
        // a grid at 1e300 rad: adding a turn changes nothing there either
        assert!(wrap_heading(0.0, &[1e300]).is_finite());

        assert!(heading_covered(PI, &grid));
        assert!(heading_covered(-PI, &grid));
        assert!(!heading_covered(0.0, &grid));
        assert!(!heading_covered(f64::NAN, &grid));
        let grid = [0.5 * PI, PI];
        assert!(heading_covered(0.75 * PI, &grid));
        assert!(heading_covered(0.5 * PI - 1e-12, &grid));
        assert!(!heading_covered(1.5 * PI, &grid));
        assert!(!heading_covered(0.0, &grid));
    }
}
