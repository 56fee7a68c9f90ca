//! The paper's results reproduced (core `reproduce`), as the page shows them: each one's
//! table as the core builds it, and the filter figures' charts.

use gyroarray::format::Table;
use gyroarray::model::presets;
use gyroarray::reproduce;
use serde::Serialize;

use super::Charts;

/// A reproduction shown as figures (drawn in their own sections) and a table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReproductionView {
    /// Chart specs by canvas id (Figures 2 and 11).
    pub charts: Charts,
    /// The table.
    pub table: Table,
}

/// Table 1 for the four ρ of the paper.
pub fn table1() -> Table {
    reproduce::table1().table()
}

/// Table 5 in silico beside the paper's numbers and the theory's.
pub fn table5() -> Table {
    reproduce::table5(1).table()
}

/// Tables 2–4: the Table 2 array simulated with three seeds, its correlations estimated back.
pub fn tables2_4() -> Table {
    reproduce::tables2_4([1, 2, 3]).table()
}

/// Figure 11: the experiment's filter, the bandwidth the paper reads (40 Hz) and ours.
pub fn figure11() -> Result<ReproductionView, String> {
    let model = presets::experiment()
        .validate()
        .map_err(|e| e.to_string())?;
    Ok(ReproductionView {
        charts: super::gain_views(&model)?.charts,
        table: reproduce::figure11().map_err(|e| e.to_string())?.table(),
    })
}

/// Figure 2: P(t) and K(t) for the paper's Section 2 settings.
pub fn figure2() -> Result<ReproductionView, String> {
    let model = presets::figure2().validate().map_err(|e| e.to_string())?;
    Ok(ReproductionView {
        charts: super::gain_views(&model)?.charts,
        table: reproduce::figure2().map_err(|e| e.to_string())?.table(),
    })
}
