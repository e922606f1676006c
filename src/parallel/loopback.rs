//! Ranks as threads of one process: a [`Communicator`] whose exchange is a shared mailbox and
//! a barrier. It runs the same decomposition as MPI does, so tests compare rank counts without
//! mpirun; a rank that stops arriving is reported after [`STALL`], never waited on forever.

use super::comm::Communicator;
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// How long a rank waits at a barrier for the others before it gives up (a rank that panicked
/// or took another branch of the schedule).
pub const STALL: Duration = Duration::from_secs(300);

struct Shared {
    size: usize,
    /// `mail[to][from]`.
    mail: Mutex<Vec<Vec<Vec<f32>>>>,
    gate: Mutex<(usize, u64)>,
    turned: Condvar,
}

impl Shared {
    /// Waits until every rank has arrived (a generation-counting barrier with a timeout).
    fn barrier(&self, rank: usize) {
        let mut g = self.gate.lock().unwrap();
        let generation = g.1;
        g.0 += 1;
        if g.0 == self.size {
            *g = (0, generation + 1);
            self.turned.notify_all();
            return;
        }
        let (g, timeout) = self
            .turned
            .wait_timeout_while(g, STALL, |g| g.1 == generation)
            .unwrap();
        drop(g);
        assert!(
            !timeout.timed_out(),
            "rank {rank}: the other ranks did not reach the exchange within {STALL:?}"
        );
    }
}

/// One rank of an in-process group.
pub struct Loopback {
    rank: usize,
    shared: Arc<Shared>,
}

impl Loopback {
    /// `size` ranks sharing one mailbox: hand one to each thread.
    pub fn group(size: usize) -> Vec<Loopback> {
        let shared = Arc::new(Shared {
            size,
            mail: Mutex::new(vec![vec![Vec::new(); size]; size]),
            gate: Mutex::new((0, 0)),
            turned: Condvar::new(),
        });
        (0..size)
            .map(|rank| Loopback {
                rank,
                shared: shared.clone(),
            })
            .collect()
    }
}

impl Communicator for Loopback {
    fn rank(&self) -> usize {
        self.rank
    }
    fn size(&self) -> usize {
        self.shared.size
    }
    fn exchange(&self, out: Vec<Vec<f32>>) -> Vec<Vec<f32>> {
        assert_eq!(out.len(), self.size());
        {
            let mut mail = self.shared.mail.lock().unwrap();
            for (to, words) in out.into_iter().enumerate() {
                mail[to][self.rank] = words;
            }
        }
        // Everyone has posted; take this rank's row; then wait until every row is taken before
        // anyone posts the next round.
        self.shared.barrier(self.rank);
        let mine = std::mem::replace(
            &mut self.shared.mail.lock().unwrap()[self.rank],
            vec![Vec::new(); self.size()],
        );
        self.shared.barrier(self.rank);
        mine
    }
    fn describe(&self) -> String {
        format!("{} in-process ranks (threads of one process)", self.size())
    }
}

#[cfg(test)]
mod tests {
    //! Contract: every rank receives exactly what each other rank addressed to it, in sender
    //! order, round after round; reductions give every rank the same value.
    use super::super::comm::Collectives;
    use super::*;

    #[test]
    fn exchange_delivers_by_sender_and_reductions_agree() {
        let group = Loopback::group(3);
        let results: Vec<_> = std::thread::scope(|s| {
            let handles: Vec<_> = group
                .iter()
                .map(|c| {
                    s.spawn(move || {
                        let mut got = vec![];
                        for round in 0..5 {
                            let out = (0..3)
                                .map(|to| vec![(100 * round + 10 * c.rank() + to) as f32])
                                .collect();
                            got.push(c.exchange(out));
                        }
                        (
                            got,
                            c.min_f64(c.rank() as f64 + 0.5),
                            c.sum_u64s(&[1, c.rank() as u64]),
                        )
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (me, (got, min, sums)) in results.iter().enumerate() {
            for (round, from) in got.iter().enumerate() {
                for (sender, words) in from.iter().enumerate() {
                    assert_eq!(words, &vec![(100 * round + 10 * sender + me) as f32]);
                }
            }
            assert_eq!(*min, 0.5);
            assert_eq!(sums, &vec![3, 3]);
        }
    }
}
