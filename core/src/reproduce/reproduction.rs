//! The paper's results this crate reproduces, by name: what `gyroarray reproduce` and the
//! page's buttons offer.

use crate::catalogue::catalogue;

catalogue! {
    /// One of the paper's results.
    pub enum Reproduction: "result" {
        Table1 => "table1", "Table 1: eight simulated gyros, four ρ";
        Table5 => "table5", "Table 5: the four-gyro experiment in silico";
        Tables2To4 => "tables2-4", "Tables 2–4: the RRW correlation estimated back";
        Figure4 => "fig4", "Figure 4: RF against the number of gyros";
        Figure2 => "fig2", "Figure 2: the filter's P(t) and K(t)";
        Figure11 => "fig11", "Figure 11: the filter's frequency response";
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse() {
        crate::catalogue::check_round_trip::<Reproduction>();
        let e = "table9".parse::<Reproduction>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "'table9' is not a result; choose one of table1, table5, tables2-4, fig4, fig2, fig11"
        );
    }
}
