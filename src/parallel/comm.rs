//! What a run across ranks needs from its message layer: an all-to-all exchange of word
//! buffers and reductions built on it. Open MPI (`--features mpi`) and the in-process
//! [`super::loopback`] group both provide it, so the decomposition is tested without mpirun.

/// The ranks of one run. Every rank calls every method in the same order (collective calls).
pub trait Communicator: Send + Sync + 'static {
    fn rank(&self) -> usize;
    fn size(&self) -> usize;
    /// Sends `out[r]` to rank `r` (empty: nothing) and returns what each rank sent this one,
    /// indexed by sender. `out.len()` is `size()`.
    fn exchange(&self, out: Vec<Vec<f32>>) -> Vec<Vec<f32>>;
    /// Where the ranks run, for `summary.json` ("in-process threads", "MPI: Open MPI 4.1 …").
    fn describe(&self) -> String;
}

/// Reductions over [`Communicator::exchange`]; each rank combines the same values in rank
/// order, so every rank gets the same bits.
pub trait Collectives {
    /// Every rank's words, indexed by rank.
    fn all_gather(&self, words: Vec<f32>) -> Vec<Vec<f32>>;
    fn min_f64(&self, x: f64) -> f64;
    fn max_f64(&self, x: f64) -> f64;
    /// Σ over ranks, added in rank order.
    fn sum_f64(&self, x: f64) -> f64;
    /// Every rank's count, indexed by rank.
    fn gather_u64(&self, x: u64) -> Vec<u64>;
    /// Element-wise Σ over ranks of equal-length vectors.
    fn sum_u64s(&self, v: &[u64]) -> Vec<u64>;
    /// Whether any rank says yes.
    fn any(&self, yes: bool) -> bool;
}

/// Two words holding the bits of a u64 (words travel bit for bit).
pub fn u64_words(x: u64) -> [f32; 2] {
    [f32::from_bits(x as u32), f32::from_bits((x >> 32) as u32)]
}

pub fn words_u64(w: &[f32]) -> u64 {
    u64::from(w[0].to_bits()) | (u64::from(w[1].to_bits()) << 32)
}

impl<C: Communicator + ?Sized> Collectives for C {
    fn all_gather(&self, words: Vec<f32>) -> Vec<Vec<f32>> {
        self.exchange(vec![words; self.size()])
    }
    fn min_f64(&self, x: f64) -> f64 {
        self.all_gather(u64_words(x.to_bits()).to_vec())
            .iter()
            .map(|w| f64::from_bits(words_u64(w)))
            .fold(f64::INFINITY, f64::min)
    }
    fn max_f64(&self, x: f64) -> f64 {
        self.all_gather(u64_words(x.to_bits()).to_vec())
            .iter()
            .map(|w| f64::from_bits(words_u64(w)))
            .fold(f64::NEG_INFINITY, f64::max)
    }
    fn sum_f64(&self, x: f64) -> f64 {
        self.all_gather(u64_words(x.to_bits()).to_vec())
            .iter()
            .map(|w| f64::from_bits(words_u64(w)))
            .sum()
    }
    fn gather_u64(&self, x: u64) -> Vec<u64> {
        self.all_gather(u64_words(x).to_vec())
            .iter()
            .map(|w| words_u64(w))
            .collect()
    }
    fn sum_u64s(&self, v: &[u64]) -> Vec<u64> {
        let words: Vec<f32> = v.iter().flat_map(|&x| u64_words(x)).collect();
        let mut sum = vec![0u64; v.len()];
        for from in self.all_gather(words) {
            for (s, w) in sum.iter_mut().zip(from.chunks(2)) {
                *s += words_u64(w);
            }
        }
        sum
    }
    fn any(&self, yes: bool) -> bool {
        self.gather_u64(u64::from(yes)).iter().any(|&x| x != 0)
    }
}
