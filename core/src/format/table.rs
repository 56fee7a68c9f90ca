//! A result table, built once for the CLI and the page alike: a header and rows of cells,
//! each cell's text formatted by [`crate::format`], with its number, standard error,
//! basis and [`Verdict`] kept beside it. Rendered as aligned text ([`Table::text`], the CLI)
//! and CSV ([`Table::csv`], both downloads); the page puts the cells' text into HTML as it is.

use crate::analysis::measure::{Basis, Value};
use crate::format;
use serde::de::{Deserializer, Error as _};
use serde::ser::{SerializeStruct, Serializer};
use serde::{Deserialize, Serialize};

/// Significant digits of a measured value at least (it gets more when its standard error
/// is small: see [`format::value_se`]).
const MEASURED_DIGITS: i32 = 3;
/// Significant digits of a number without a standard error.
const PLAIN_DIGITS: i32 = 4;

/// One cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// What the page shows.
    pub text: String,
    /// The number shown, unrounded, if the cell is a number.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// Its standard error, if it is a measured value.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub std_err: Option<f64>,
    /// How a measured value was obtained; a read-out or a mix is marked in the text.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) basis: Option<Basis>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) verdict: Option<Verdict>,
}

/// A cross-check's verdict on a cell: its kind and its words, one for every surface, by [`Verdict::named`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Verdict {
    Agrees,
    Differs,
    CannotCompare,
    AboveMean,
    DisagreesWithTerms,
}

impl Verdict {
    pub(crate) const ALL: [Verdict; 5] = [
        Verdict::Agrees,
        Verdict::Differs,
        Verdict::CannotCompare,
        Verdict::AboveMean,
        Verdict::DisagreesWithTerms,
    ];

    fn named(self) -> (&'static str, &'static str) {
        match self {
            Verdict::Agrees => ("agrees", "agrees"),
            Verdict::Differs => ("differs", "differs: see the notes"),
            Verdict::CannotCompare => ("cannot-compare", "cannot be compared: see the notes"),
            Verdict::AboveMean => ("above-mean", "above the mean's: see the notes"),
            Verdict::DisagreesWithTerms => (
                "disagrees-with-terms",
                "disagrees with its Allan terms: see the notes",
            ),
        }
    }

    pub(crate) fn words(self) -> &'static str {
        self.named().1
    }
}

impl Serialize for Verdict {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (kind, words) = self.named();
        let mut v = s.serialize_struct("Verdict", 2)?;
        v.serialize_field("kind", kind)?;
        v.serialize_field("words", words)?;
        v.end()
    }
}

impl<'de> Deserialize<'de> for Verdict {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Verdict, D::Error> {
        #[derive(Deserialize)]
        struct Kind {
            kind: String,
        }
        let k = Kind::deserialize(d)?.kind;
        Verdict::ALL
            .into_iter()
            .find(|v| v.named().0 == k)
            .ok_or_else(|| D::Error::custom(format!("no verdict '{k}'")))
    }
}

impl Cell {
    /// Text only (a row label, a word).
    pub fn text(text: impl Into<String>) -> Cell {
        Cell {
            text: text.into(),
            value: None,
            std_err: None,
            basis: None,
            verdict: None,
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
            ..Cell::text("")
        }
    }

    /// A number as a source prints it (the paper's tables): every digit it has.
    pub(crate) fn printed(v: f64) -> Cell {
        Cell::labelled(v, v.to_string())
    }

    /// A number, or "—".
    pub fn maybe(v: Option<f64>) -> Cell {
        v.map_or_else(Cell::missing, Cell::number)
    }

    /// A measured value: "value ± standard error", with "(r)" after a paper read-out and
    /// "(m)" after a mix of bases ([`MARKS`] says so in words).
    pub(crate) fn measured(v: &Value) -> Cell {
        let mark = match v.basis {
            Basis::Readout => " (r)",
            Basis::Mixed => " (m)",
            _ => "",
        };
        Cell {
            text: format!(
                "{}{mark}",
                format::value_se(v.value, v.std_err, MEASURED_DIGITS)
            ),
            value: Some(v.value),
            std_err: Some(v.std_err),
            basis: Some(v.basis),
            verdict: None,
        }
    }

    /// An estimate "value ± standard error" of no particular basis (a correlation, a
    /// theory value from estimated inputs).
    pub(crate) fn estimate(value: f64, std_err: f64) -> Cell {
        Cell {
            text: format::value_se(value, std_err, MEASURED_DIGITS),
            value: Some(value),
            std_err: Some(std_err),
            ..Cell::text("")
        }
    }

    /// A number with the text given (a rate with where it came from, a count in words).
    pub(crate) fn labelled(v: f64, text: impl Into<String>) -> Cell {
        Cell {
            value: Some(v),
            ..Cell::text(text)
        }
    }

    /// A measured value, or "—".
    pub(crate) fn maybe_measured(v: Option<&Value>) -> Cell {
        v.map_or_else(Cell::missing, Cell::measured)
    }

    pub(crate) fn judged(self, verdict: Option<Verdict>) -> Cell {
        Cell { verdict, ..self }
    }

    /// Its text with its verdict's words after it in parentheses (the CLI's).
    fn shown(&self) -> String {
        match self.verdict {
            Some(v) => format!("{} ({})", self.text, v.words()),
            None => self.text.clone(),
        }
    }
}

/// What [`Cell::measured`]'s marks mean, for a caption or a legend.
pub const MARKS: &str = "value ± one standard error; (r) = the paper's slope read-out, used \
where the weighted least-squares fit leaves the term unresolved, (m) = from values of mixed bases";

/// A table: `head` names the columns (units in the names), every row has one cell per column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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

    /// The table as aligned text (the CLI): the caption wrapped above, the headings, a rule,
    /// then the rows; the first column left-aligned, the others right-aligned.
    pub fn text(&self) -> String {
        let rows: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| r.iter().map(Cell::shown).collect())
            .collect();
        let width = |c: usize| {
            std::iter::once(&self.head[c])
                .chain(rows.iter().map(|r| &r[c]))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        };
        let widths: Vec<usize> = (0..self.head.len()).map(width).collect();
        let line = |cells: &mut dyn Iterator<Item = &String>| {
            let mut line = String::new();
            for (c, (cell, w)) in cells.zip(&widths).enumerate() {
                let pad = " ".repeat(w - cell.chars().count());
                if c == 0 {
                    line.push_str(cell);
                    line.push_str(&pad);
                } else {
                    line.push_str("  ");
                    line.push_str(&pad);
                    line.push_str(cell);
                }
            }
            line.trim_end().to_string() + "\n"
        };
        let mut out = self
            .caption
            .as_deref()
            .map_or_else(String::new, format::wrap);
        out.push_str(&line(&mut self.head.iter()));
        let rule = widths.iter().sum::<usize>() + 2 * widths.len().saturating_sub(1);
        out.push_str(&"-".repeat(rule));
        out.push('\n');
        for row in &rows {
            out.push_str(&line(&mut row.iter()));
        }
        out
    }

    /// The table as CSV (the downloads): one header row, numbers unrounded, and a
    /// "std. error" column, then a "verdict" one (its words), after each column with any
    /// (empty where a row has none); a cell without a number gives its text, "—" nothing.
    pub fn csv(&self) -> String {
        let any = |j: usize, has: fn(&Cell) -> bool| self.rows.iter().any(|r| has(&r[j]));
        let with: Vec<(bool, bool)> = (0..self.head.len())
            .map(|j| {
                (
                    any(j, |c| c.std_err.is_some()),
                    any(j, |c| c.verdict.is_some()),
                )
            })
            .collect();
        let mut out = String::new();
        let head = self.head.iter().zip(&with).flat_map(|(h, &(se, ver))| {
            std::iter::once(h.clone())
                .chain(se.then(|| format!("{h} std. error")))
                .chain(ver.then(|| format!("{h} verdict")))
        });
        format::csv_row(&mut out, head);
        for row in &self.rows {
            let fields = row.iter().zip(&with).flat_map(|(c, &(se, ver))| {
                let v = match c.value {
                    Some(v) => format::csv_number(Some(&v)),
                    None if c.text == "—" => String::new(),
                    None => c.text.clone(),
                };
                let words = || c.verdict.map_or("", Verdict::words).to_string();
                std::iter::once(v)
                    .chain(se.then(|| format::csv_number(c.std_err.as_ref())))
                    .chain(ver.then(words))
            });
            format::csv_row(&mut out, fields);
        }
        out
    }

    /// Rewrites the plain numbers of each column (cells as [`Cell::number`] made them, without
    /// a verdict) in one notation, by [`format::column`].
    fn one_notation_per_column(&mut self) {
        for j in 0..self.head.len() {
            let plain: Vec<(usize, f64)> = self
                .rows
                .iter()
                .enumerate()
                .filter_map(|(i, row)| {
                    let c = &row[j];
                    match (c.value, c.std_err, c.verdict) {
                        (Some(v), None, None)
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
