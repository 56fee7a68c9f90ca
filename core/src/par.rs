//! Independent pieces of work spread over the cores: each channel of a record, each τ of a
//! curve, each replica of a bootstrap or a Monte Carlo.
//!
//! With the crate feature `parallel` (the CLI enables it) the pieces run on rayon's global
//! pool, whose size is the number of cores or `RAYON_NUM_THREADS`; without it (the wasm
//! module) they run one after the other on the calling thread. Either way the results come
//! back as a `Vec` in index order, and every caller reduces that `Vec` sequentially, so a
//! result is the same to the bit on any number of threads: parallelism changes when a piece
//! runs, never what it computes or the order in which pieces are combined. A piece never
//! takes a random number from a stream another piece uses (a replica is seeded by its index).

/// `f(0)`, `f(1)`, … `f(n − 1)`, computed on the cores and returned in index order.
pub(crate) fn map_indexed<T, F>(n: usize, f: F) -> Vec<T>
where
    T: Send,
    F: Fn(usize) -> T + Sync + Send,
{
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..n).map(f).collect()
    }
}

/// `f` of each of `items` (given up to it), computed on the cores and returned in the items'
/// order.
pub(crate) fn map_owned<I, T, F>(items: Vec<I>, f: F) -> Vec<T>
where
    I: Send,
    T: Send,
    F: Fn(I) -> T + Sync + Send,
{
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        items.into_par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        items.into_iter().map(f).collect()
    }
}

/// `(a(), b())`, the two computed on the cores.
pub(crate) fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    #[cfg(feature = "parallel")]
    {
        rayon::join(a, b)
    }
    #[cfg(not(feature = "parallel"))]
    {
        (a(), b())
    }
}

#[cfg(all(test, feature = "parallel"))]
mod tests;
