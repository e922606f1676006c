//! Which ranks this process belongs to when it starts: an MPI launch (`mpirun -np N sluice
//! run …`, with `--features mpi`), or none (the whole run here).

use super::halo::Ranks;

/// Processes the launcher started, if this process was started by an MPI launcher.
pub fn launcher_size() -> Option<usize> {
    ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"]
        .iter()
        .find_map(|v| std::env::var(v).ok()?.trim().parse().ok())
}

/// Processes of this launch on this machine (their cores are shared out between them).
pub fn local_size() -> Option<usize> {
    ["OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"]
        .iter()
        .find_map(|v| std::env::var(v).ok()?.trim().parse().ok())
}

/// This process's ranks: `Some` under an MPI launcher in a build with MPI; an error when
/// launched as several processes by a build without it (each would run the whole case into
/// the same directory).
pub fn ranks() -> Result<Option<Ranks>, String> {
    #[cfg(feature = "mpi")]
    if let Some(m) = super::mpi::MpiRanks::from_launcher() {
        return Ok(Some(Ranks(std::sync::Arc::new(m))));
    }
    match launcher_size() {
        Some(n) if n > 1 => Err(format!(
            "started as {n} MPI processes, but this build has no MPI: build it with \
             `cargo build --release --features mpi` (Open MPI: openmpi-bin libopenmpi-dev \
             libclang-dev)"
        )),
        _ => Ok(None),
    }
}
