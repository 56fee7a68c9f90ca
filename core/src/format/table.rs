//! A result table, for the CLI and the page alike: a header and rows of cells, each cell's text already
//! formatted by [`crate::format`] and its number kept beside it for
//! the page's `data-value` and the table's CSV export.

use crate::analysis::measure::Value;
use crate::format;
use serde::Serialize;

/// Significant digits of a measured value at least (it gets more when its standard error
/// is small: see [`format::value_se`]).
const MEASURED_DIGITS: i32 = 3;
/// Significant digits of a number without a standard error.
const PLAIN_DIGITS: i32 = 4;

/// One cell.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// What the page shows.
    pub text: String,
    /// The number shown, unrounded, if the cell is a number.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// Its standard error, if it is a measured value.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub std_err: Option<f64>,
}

impl Cell {
    /// Text only (a row label, a word).
    pub fn text(text: impl Into<String>) -> Cell {
        Cell {
            text: text.into(),
            value: None,
            std_err: None,
        }
    }

    /// An absent value, shown as "—".
    pub fn missing() -> Cell {
        Cell::text("—")
    }

    /// A number without a standard error (a theory value, a paper's number, a count).
    pub fn number(v: f64) -> Cell {
        Cell {
            text: format::number(v, PLAIN_DIGITS),
            value: Some(v),
            std_err: None,
        }
    }

    /// A number, or "—".
    pub fn maybe(v: Option<f64>) -> Cell {
        v.map_or_else(Cell::missing, Cell::number)
    }

    /// A measured value: "value ± standard error".
    pub fn measured(v: &Value) -> Cell {
        Cell {
            text: format::value_se(v.value, v.std_err, MEASURED_DIGITS),
            value: Some(v.value),
            std_err: Some(v.std_err),
        }
    }

    /// A measured value, or "—".
    pub fn maybe_measured(v: Option<&Value>) -> Cell {
        v.map_or_else(Cell::missing, Cell::measured)
    }
}

/// A table: `head` names the columns (units in the names), every row has one cell per column.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table {
    /// Caption, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub caption: Option<String>,
    /// Column headings.
    pub head: Vec<String>,
    /// Rows, each with one cell per heading.
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// An empty table with these headings.
    pub fn new<S: AsRef<str>>(head: &[S]) -> Table {
        Table {
            caption: None,
            head: head.iter().map(|h| h.as_ref().to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// The table with this caption.
    pub fn captioned(mut self, caption: impl Into<String>) -> Table {
        self.caption = Some(caption.into());
        self
    }

    /// Appends a row.
    ///
    /// # Panics
    /// If the row does not have one cell per heading (a bug in the view that built it).
    pub fn row(&mut self, cells: Vec<Cell>) {
        assert_eq!(
            cells.len(),
            self.head.len(),
            "a row of table '{:?}' has {} cells for {} headings",
            self.head.first(),
            cells.len(),
            self.head.len()
        );
        self.rows.push(cells);
        self.one_notation_per_column();
    }

    /// Rewrites the plain numbers of each column (cells as [`Cell::number`] made them) in one
    /// notation, by [`format::column`].
    fn one_notation_per_column(&mut self) {
        for j in 0..self.head.len() {
            let plain: Vec<(usize, f64)> = self
                .rows
                .iter()
                .enumerate()
                .filter_map(|(i, row)| {
                    let c = &row[j];
                    match (c.value, c.std_err) {
                        (Some(v), None)
                            if c.text == format::number(v, PLAIN_DIGITS)
                                || c.text == format::sci(v, PLAIN_DIGITS) =>
                        {
                            Some((i, v))
                        }
                        _ => None,
                    }
                })
                .collect();
            let values: Vec<f64> = plain.iter().map(|&(_, v)| v).collect();
            for ((i, _), text) in plain.into_iter().zip(format::column(&values, PLAIN_DIGITS)) {
                self.rows[i][j].text = text;
            }
        }
    }
}
