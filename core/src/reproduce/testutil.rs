//! Shared, computed-once results for the tests (tests run in parallel threads).

use std::sync::OnceLock;

use super::{Table1, Table5};

/// Standard errors allowed between an estimate and the value it should recover: two-sided
/// 0.27 % per check for a normal estimate.
pub(crate) const TOLERANCE_SIGMAS: f64 = 3.0;

/// [`super::table1()`] (seed 1), computed once.
pub(super) fn table1() -> &'static Table1 {
    static T: OnceLock<Table1> = OnceLock::new();
    T.get_or_init(super::table1)
}

/// [`super::table5()`] with seed 1, computed once.
pub(super) fn table5() -> &'static Table5 {
    static T: OnceLock<Table5> = OnceLock::new();
    T.get_or_init(|| super::table5(1))
}
