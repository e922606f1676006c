//! Ranks as MPI processes (`--features mpi`, rsmpi over the system's MPI): the
//! [`Communicator`] of `mpirun -np N sluice run SCENE --headless`. The exchange is one
//! `MPI_Alltoall` of the word counts and one `MPI_Alltoallv` of the words.

use super::comm::Communicator;
use mpi::datatype::{Partition, PartitionMut};
use mpi::environment::Universe;
use mpi::topology::SimpleCommunicator;
use mpi::traits::{Communicator as _, CommunicatorCollectives as _};
use mpi::{Count, Threading};
use std::sync::Mutex;

/// This process's rank of `MPI_COMM_WORLD`. Holding it keeps MPI initialised; dropping it
/// finalises MPI.
pub struct MpiRanks {
    world: Mutex<SimpleCommunicator>,
    rank: usize,
    size: usize,
    library: String,
    // Declared last: finalised after the communicator is gone.
    _universe: Universe,
}

// MPI is initialised with `MPI_THREAD_SERIALIZED`: calls may come from any thread, one at a
// time; the mutex is what serialises them (a split run's collective calls are ordered by the
// schedule anyway).
unsafe impl Send for MpiRanks {}
unsafe impl Sync for MpiRanks {}

impl MpiRanks {
    /// Initialises MPI, or None when this process was not started by an MPI launcher
    /// (then the run is the whole run, as without the feature).
    pub fn from_launcher() -> Option<MpiRanks> {
        let launched = [
            "OMPI_COMM_WORLD_SIZE",
            "PMI_SIZE",
            "PMIX_RANK",
            "MPI_LOCALNRANKS",
        ]
        .iter()
        .any(|v| std::env::var_os(v).is_some());
        if !launched {
            return None;
        }
        let (universe, level) = mpi::initialize_with_threading(Threading::Serialized)?;
        assert!(
            level >= Threading::Serialized,
            "this MPI library gives {level:?} threading; a split run needs at least Serialized"
        );
        let world = universe.world();
        Some(MpiRanks {
            rank: world.rank() as usize,
            size: world.size() as usize,
            library: mpi::environment::library_version().unwrap_or_default(),
            world: Mutex::new(world),
            _universe: universe,
        })
    }
}

impl Communicator for MpiRanks {
    fn rank(&self) -> usize {
        self.rank
    }
    fn size(&self) -> usize {
        self.size
    }
    fn exchange(&self, out: Vec<Vec<f32>>) -> Vec<Vec<f32>> {
        assert_eq!(out.len(), self.size);
        let world = self.world.lock().unwrap();
        let send_counts: Vec<Count> = out.iter().map(|w| w.len() as Count).collect();
        let mut recv_counts = vec![0 as Count; self.size];
        world.all_to_all_into(&send_counts[..], &mut recv_counts[..]);
        let offsets = |counts: &[Count]| -> Vec<Count> {
            counts
                .iter()
                .scan(0, |acc, &c| {
                    let at = *acc;
                    *acc += c;
                    Some(at)
                })
                .collect()
        };
        let (send_displs, recv_displs) = (offsets(&send_counts), offsets(&recv_counts));
        let send: Vec<f32> = out.concat();
        let mut recv = vec![0f32; recv_counts.iter().map(|&c| c as usize).sum()];
        {
            let partition = Partition::new(&send[..], &send_counts[..], &send_displs[..]);
            let mut into = PartitionMut::new(&mut recv[..], &recv_counts[..], &recv_displs[..]);
            world.all_to_all_varcount_into(&partition, &mut into);
        }
        recv_counts
            .iter()
            .zip(&recv_displs)
            .map(|(&c, &at)| recv[at as usize..(at + c) as usize].to_vec())
            .collect()
    }
    fn describe(&self) -> String {
        // "Open MPI v4.1.4, package: …": the name and version.
        let lib = self
            .library
            .split([',', '\n', '\0'])
            .next()
            .unwrap_or("")
            .trim();
        format!("{} MPI processes ({lib})", self.size)
    }
}
