//! Row-major upper-triangle indexing of the core's 6x6 symmetric matrices
//! (A, P): entry (i, j), i <= j, is word `tri_index(i, j)` of 21.

/// Index of (i, j) in the row-major upper triangle of a 6x6 (the pair is
/// ordered first, so (j, i) gives the same index).
pub fn tri_index(i: usize, j: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    i * 6 - i * (i.saturating_sub(1)) / 2 - if i > 0 { i } else { 0 } + j
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_21_pairs_take_the_21_words_in_row_major_order() {
        let mut k = 0;
        for i in 0..6 {
            for j in i..6 {
                assert_eq!(tri_index(i, j), k);
                assert_eq!(tri_index(j, i), k);
                k += 1;
            }
        }
        assert_eq!(k, 21);
    }
}
