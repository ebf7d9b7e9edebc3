//! Order statistics over per-frame measures (changes, speeds, heights), shared by the
//! methods and the harness so that both read a quantile the same way.

/// The `q`-quantile (0..=1) of `values` by linear interpolation between order
/// statistics (sorted by `f64::total_cmp`); `None` for no values.
pub fn quantile(mut values: Vec<f64>, q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let position = q.clamp(0.0, 1.0) * (values.len() - 1) as f64;
    let below = position.floor() as usize;
    let above = position.ceil() as usize;
    let t = position - below as f64;
    Some(values[below] * (1.0 - t) + values[above] * t)
}

/// The `p`-quantile (0..=1) of `values` as the order statistic nearest to it (no
/// interpolation; `values` is reordered); `None` for no values.
pub fn nearest_rank(values: &mut [f64], p: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let index = ((values.len() - 1) as f64 * p).round() as usize;
    let (_, value, _) = values.select_nth_unstable_by(index, f64::total_cmp);
    Some(*value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_by_hand() {
        assert_eq!(quantile(vec![3.0, 1.0, 2.0, 4.0, 5.0], 0.5), Some(3.0));
        assert!((quantile(vec![0.0, 10.0], 0.99).unwrap() - 9.9).abs() < 1e-12);
        assert_eq!(quantile(Vec::new(), 0.5), None);
        assert_eq!(nearest_rank(&mut [4.0, 1.0, 3.0, 2.0], 0.5), Some(3.0));
        assert_eq!(nearest_rank(&mut [0.0, 10.0], 0.4), Some(0.0));
        assert_eq!(nearest_rank(&mut [], 0.5), None);
    }
}
