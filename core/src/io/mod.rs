//! Records in and out: CSV ([`csv`]) and NumPy `.npy` ([`npy`]) readers and writers, ROS
//! bags, MCAP and PX4 ULog read into a [`log::Log`] ([`binlog`]), the
//! reader chosen by a file's content ([`input`]), what a reader found in a log before a
//! record is chosen from it ([`log`]; units and quantities from a text header, [`header`]).
//! Every reader's log becomes a record by one
//! step ([`assemble`]): the channels chosen ([`choose`]), the stamps put on a uniform grid
//! with their jitter and gaps ([`timing`]), units converted, sanity notes ([`sanity`]) and
//! what was read, for the user ([`report`]).
//! No file system here: readers take bytes, text or a reader.

pub mod assemble;
pub mod binlog;
pub mod choose;
pub mod csv;
pub mod header;
pub mod input;
pub mod log;
pub mod npy;
pub mod options;
pub mod report;
pub mod sanity;
pub mod timing;

/// Why a read from a source failed: the file was read and refused (`E`, the reader's
/// error), or the source itself failed.
#[derive(Debug, thiserror::Error)]
pub enum ReadFromError<E> {
    /// The file was read and refused.
    #[error(transparent)]
    File(E),
    /// The source failed.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

impl<E> ReadFromError<E> {
    /// The refusal as another error, the source's failure as it is.
    pub(crate) fn map<F>(self, f: impl FnOnce(E) -> F) -> ReadFromError<F> {
        match self {
            ReadFromError::File(e) => ReadFromError::File(f(e)),
            ReadFromError::Io(e) => ReadFromError::Io(e),
        }
    }

    /// The refusal, for a source in memory.
    ///
    /// # Panics
    /// On [`ReadFromError::Io`]: bytes in memory read without failing.
    pub(crate) fn in_memory(self) -> E {
        match self {
            ReadFromError::File(e) => e,
            ReadFromError::Io(e) => panic!("reading bytes in memory failed: {e}"),
        }
    }
}
