//! The one way to walk a box of lattice points: every index of `counts`, the first axis fastest
//! (the order particles are generated in, so it is part of what a run's ids mean).

/// Every index `[i_0, …, i_{D−1}]` with `i_k < counts[k]`, `i_0` varying fastest. A count of 1
/// pads an axis a caller does not use.
pub fn lattice_indices<const D: usize>(counts: [usize; D]) -> impl Iterator<Item = [usize; D]> {
    let total: usize = counts.iter().product();
    (0..total).map(move |code| {
        let mut c = code;
        std::array::from_fn(|k| {
            let i = c % counts[k];
            c /= counts[k];
            i
        })
    })
}

#[cfg(test)]
mod tests {
    //! Contract: each index once, first axis fastest, none for an empty axis.
    use super::*;

    #[test]
    fn first_axis_fastest_each_index_once() {
        let all: Vec<[usize; 2]> = lattice_indices([3, 2]).collect();
        assert_eq!(all, [[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1]]);
        assert_eq!(lattice_indices([4, 0, 2]).count(), 0);
        assert_eq!(lattice_indices([2, 3, 4]).count(), 24);
    }
}
