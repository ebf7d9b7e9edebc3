//! Counts in what the commands print: `1 boundary`, `2 boundaries`.

/// `count` followed by the noun for that many: `counted(1, "clip", "clips")` is `1 clip`.
pub fn counted(count: usize, one: &str, many: &str) -> String {
    format!("{count} {}", if count == 1 { one } else { many })
}

#[cfg(test)]
mod tests {
    use super::counted;

    #[test]
    fn one_takes_the_singular_and_every_other_count_the_plural() {
        assert_eq!(counted(1, "boundary", "boundaries"), "1 boundary");
        assert_eq!(counted(0, "boundary", "boundaries"), "0 boundaries");
        assert_eq!(counted(2, "clip", "clips"), "2 clips");
    }
}
