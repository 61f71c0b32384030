//! The deflection wave front of a shock (§3.3.1, Fig. 5): the deflection of a profile relative to
//! the profile at the time of the shock, and the position of its minimum, frame by frame. The speed
//! is a straight-line fit of these (t, position) points, done elsewhere.

/// Position along `arc` (the grid's arc length, any unit) of the minimum of the deflection
/// `profile − shock_profile` (NaN-aware), refined between grid samples by the parabola through the
/// minimum and its two neighbours. NaN when no sample has a deflection.
pub fn front_position(arc: &[f64], shock_profile: &[f64], profile: &[f64]) -> f64 {
    let d: Vec<f64> = profile
        .iter()
        .zip(shock_profile)
        .map(|(p, s)| p - s)
        .collect();
    let Some((k, _)) = d
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1))
    else {
        return f64::NAN;
    };
    if k == 0 || k + 1 >= d.len() || !d[k - 1].is_finite() || !d[k + 1].is_finite() {
        return arc[k];
    }
    // Vertex of the parabola through (−1, d[k−1]), (0, d[k]), (1, d[k+1]) on a uniform grid.
    let (l, c, r) = (d[k - 1], d[k], d[k + 1]);
    let curv = l - 2.0 * c + r;
    let t = if curv > 0.0 {
        0.5 * (l - r) / curv
    } else {
        0.0
    };
    let h = if t >= 0.0 {
        arc[k + 1] - arc[k]
    } else {
        arc[k] - arc[k - 1]
    };
    arc[k] + t.clamp(-0.5, 0.5) * h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_of_a_travelling_dip() {
        // A Gaussian dip travelling toward the base at 1.7 grid steps per frame, on a static bend.
        let arc: Vec<f64> = (0..200).map(|k| k as f64 * 0.5).collect();
        let bend: Vec<f64> = arc.iter().map(|a| 1e-3 * a * a).collect();
        for frame in 0..20 {
            let centre = 80.0 - 0.85 * frame as f64;
            let p: Vec<f64> = arc
                .iter()
                .zip(&bend)
                .map(|(a, b)| b - 2.0 * (-(a - centre).powi(2) / 8.0).exp())
                .collect();
            let x = front_position(&arc, &bend, &p);
            // The parabola through three samples of a Gaussian of σ = 4 samples: better than 0.05 step.
            assert!((x - centre).abs() < 0.025, "frame {frame}: {x} vs {centre}");
        }
        assert!(front_position(&arc[..2], &[f64::NAN; 2], &[1.0, 2.0]).is_nan());
    }
}
