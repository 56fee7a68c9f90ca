//! Chart specifications: owned, serializable descriptions of every chart the page draws.
//!
//! The worker builds them (see [`crate::views`]) and sends them to the main thread as JSON;
//! [`render`] draws one on any plotters backend (the canvas in the page, SVG for exports and
//! native tests). Long time series arrive already reduced to a min/max envelope
//! ([`envelope`]), so neither the transfer nor the drawing grows with the record length.

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use crate::charts::style::Role;
use crate::charts::{self, ChartError};

/// A series' role by name: `gyro:i`, `series:i`, `kalman`, `optimal`, `mean`, `theory`.
pub fn role(name: &str) -> Role {
    let index = |s: &str| s.parse::<usize>().unwrap_or(0);
    match name.split_once(':') {
        Some(("gyro", i)) => Role::Gyro(index(i)),
        Some(("series", i)) => Role::Series(index(i)),
        _ => match name {
            "kalman" => Role::Kalman,
            "optimal" => Role::Optimal,
            "mean" => Role::Mean,
            "theory" => Role::Theory,
            _ => Role::Series(0),
        },
    }
}

/// A named series of values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Role name (see [`role`]).
    pub role: String,
    /// Values.
    pub values: Vec<f64>,
}

/// One Allan curve with an optional confidence band.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AllanCurveSpec {
    /// Legend text.
    pub label: String,
    /// Role name.
    pub role: String,
    /// τ (s).
    pub tau_s: Vec<f64>,
    /// Allan deviation in the chart's unit.
    pub adev: Vec<f64>,
    /// Lower confidence limit (empty: no band).
    #[serde(default)]
    pub lo: Vec<f64>,
    /// Upper confidence limit.
    #[serde(default)]
    pub hi: Vec<f64>,
    /// Number of terms in each τ's sum (for exports; the chart does not draw it).
    #[serde(default)]
    pub n: Vec<usize>,
}

/// A labelled line of slope ±½ through a point, or a marker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GuideSpec {
    /// log–log slope (−0.5 ARW, +0.5 RRW).
    pub slope: f64,
    /// τ of the anchor (s).
    pub tau_s: f64,
    /// Value at the anchor.
    pub value: f64,
    /// Label.
    pub label: String,
}

/// A noise-density curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PsdCurveSpec {
    /// Legend text.
    pub label: String,
    /// Role name.
    pub role: String,
    /// Frequencies (Hz).
    pub freq_hz: Vec<f64>,
    /// √PSD in the chart's unit.
    pub density: Vec<f64>,
}

/// A horizontal read-out level.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LevelSpec {
    /// Value.
    pub value: f64,
    /// Label.
    pub label: String,
    /// Role name.
    pub role: String,
}

/// A frequency response curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResponseSpec {
    /// Legend text.
    pub label: String,
    /// Role name.
    pub role: String,
    /// Frequencies (Hz).
    pub freq_hz: Vec<f64>,
    /// |G| in dB.
    pub magnitude_db: Vec<f64>,
    /// Phase (degrees), if drawn.
    #[serde(default)]
    pub phase_deg: Option<Vec<f64>>,
    /// −3 dB bandwidth to mark (Hz).
    #[serde(default)]
    pub bandwidth_hz: Option<f64>,
}

/// One curve of Figure 4.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RfCurveSpec {
    /// The constant correlation.
    pub rho: f64,
    /// Array sizes.
    pub n: Vec<usize>,
    /// Reduction factors.
    pub rf: Vec<f64>,
}

/// Every chart the page draws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ChartSpec {
    /// Rate against time (Figures 5–8).
    Timeseries {
        /// Title.
        title: String,
        /// Time of the first value (s).
        t0_s: f64,
        /// Time between values (s).
        dt_s: f64,
        /// The series.
        series: Vec<Series>,
    },
    /// Allan deviation, log–log (Figures 9, 13).
    Allan {
        /// Title.
        title: String,
        /// Unit of the deviation axis.
        unit: String,
        /// Curves.
        curves: Vec<AllanCurveSpec>,
        /// Slope guides.
        #[serde(default)]
        guides: Vec<GuideSpec>,
        /// Point markers (slope is ignored).
        #[serde(default)]
        markers: Vec<GuideSpec>,
    },
    /// Noise density, log–log (Figure 12).
    Psd {
        /// Title.
        title: String,
        /// Unit of the density axis.
        unit: String,
        /// Curves.
        curves: Vec<PsdCurveSpec>,
        /// Read-out levels.
        #[serde(default)]
        levels: Vec<LevelSpec>,
    },
    /// Filter frequency response (Figure 11).
    Freqresp {
        /// Title.
        title: String,
        /// Curves.
        curves: Vec<ResponseSpec>,
    },
    /// P(t) and K(t) (Figure 2).
    Covtrace {
        /// Title.
        title: String,
        /// Time step between values (s).
        dt_s: f64,
        /// Unit of P.
        p_unit: String,
        /// P traces.
        p: Vec<Series>,
        /// K traces.
        k: Vec<Series>,
    },
    /// RF against N (Figure 4).
    Theory {
        /// Title.
        title: String,
        /// Curves.
        curves: Vec<RfCurveSpec>,
    },
    /// A fit's residuals in standard errors against τ, with the ±2 lines.
    Residuals {
        /// Title.
        title: String,
        /// Legend text.
        label: String,
        /// Role name.
        role: String,
        /// τ (s).
        tau_s: Vec<f64>,
        /// Residuals, standard errors.
        residual_sigma: Vec<f64>,
    },
    /// A correlation matrix with its numbers.
    Heatmap {
        /// Title.
        title: String,
        /// Size N.
        n: usize,
        /// Row-major values; a cell without a value (an estimate that is not a correlation)
        /// is NaN here and `null` in the JSON.
        #[serde(deserialize_with = "nullable_f64s")]
        values: Vec<f64>,
        /// Decimals shown.
        decimals: usize,
    },
}

/// Numbers where `null` stands for NaN (serde_json writes NaN as `null`).
fn nullable_f64s<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let v: Vec<Option<f64>> = Deserialize::deserialize(d)?;
    Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
}

fn series_refs(s: &[Series]) -> Vec<(&str, &[f64], Role)> {
    s.iter()
        .map(|x| (x.label.as_str(), x.values.as_slice(), role(&x.role)))
        .collect()
}

fn traces(s: &[Series]) -> Vec<charts::covtrace::Trace<'_>> {
    s.iter()
        .map(|x| charts::covtrace::Trace {
            label: &x.label,
            role: role(&x.role),
            values: &x.values,
        })
        .collect()
}

/// Draws `spec` on `area` (which it fills white first).
pub fn render<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    spec: &ChartSpec,
) -> Result<(), ChartError> {
    area.fill(&WHITE)?;
    match spec {
        ChartSpec::Timeseries {
            title,
            t0_s,
            dt_s,
            series,
        } => charts::timeseries::draw_timeseries(area, title, *t0_s, *dt_s, &series_refs(series)),
        ChartSpec::Allan {
            title,
            unit,
            curves,
            guides,
            markers,
        } => {
            let curves: Vec<_> = curves
                .iter()
                .map(|c| charts::allan::AllanCurve {
                    label: &c.label,
                    role: role(&c.role),
                    tau_s: &c.tau_s,
                    adev: &c.adev,
                    band: (!c.lo.is_empty()).then_some(charts::allan::Band {
                        lo: &c.lo,
                        hi: &c.hi,
                    }),
                    show_points: false,
                })
                .collect();
            let guides: Vec<_> = guides
                .iter()
                .map(|g| charts::allan::SlopeGuide {
                    slope: g.slope,
                    tau_s: g.tau_s,
                    value: g.value,
                    label: &g.label,
                })
                .collect();
            let markers: Vec<_> = markers
                .iter()
                .map(|m| charts::allan::Marker {
                    tau_s: m.tau_s,
                    value: m.value,
                    label: &m.label,
                })
                .collect();
            let chart = charts::allan::AllanChart {
                title,
                unit,
                curves: &curves,
                guides: &guides,
                markers: &markers,
            };
            charts::allan::draw_allan(area, &chart)
        }
        ChartSpec::Psd {
            title,
            unit,
            curves,
            levels,
        } => {
            let curves: Vec<_> = curves
                .iter()
                .map(|c| charts::psd::PsdCurve {
                    label: &c.label,
                    role: role(&c.role),
                    freq_hz: &c.freq_hz,
                    density: &c.density,
                })
                .collect();
            let levels: Vec<_> = levels
                .iter()
                .map(|l| charts::psd::Level {
                    value: l.value,
                    label: &l.label,
                    role: role(&l.role),
                })
                .collect();
            charts::psd::draw_psd(
                area,
                &charts::psd::PsdChart {
                    title,
                    unit,
                    curves: &curves,
                    levels: &levels,
                },
            )
        }
        ChartSpec::Freqresp { title, curves } => {
            let curves: Vec<_> = curves
                .iter()
                .map(|c| charts::freqresp::Response {
                    label: &c.label,
                    role: role(&c.role),
                    freq_hz: &c.freq_hz,
                    magnitude_db: &c.magnitude_db,
                    phase_deg: c.phase_deg.as_deref(),
                    bandwidth_hz: c.bandwidth_hz,
                })
                .collect();
            charts::freqresp::draw_freqresp(
                area,
                &charts::freqresp::FreqRespChart {
                    title,
                    curves: &curves,
                },
            )
        }
        ChartSpec::Covtrace {
            title,
            dt_s,
            p_unit,
            p,
            k,
        } => {
            let (p, k) = (traces(p), traces(k));
            let chart = charts::covtrace::CovTraceChart {
                title,
                abscissa: charts::covtrace::Abscissa::Time {
                    t0_s: *dt_s,
                    dt_s: *dt_s,
                },
                p_unit,
                p: &p,
                k: &k,
            };
            charts::covtrace::draw_covtrace(area, &chart)
        }
        ChartSpec::Theory { title, curves } => {
            let curves: Vec<_> = curves
                .iter()
                .map(|c| charts::theory::RfCurve {
                    rho: c.rho,
                    n: &c.n,
                    rf: &c.rf,
                })
                .collect();
            charts::theory::draw_theory(area, title, &curves)
        }
        ChartSpec::Residuals {
            title,
            label,
            role: r,
            tau_s,
            residual_sigma,
        } => charts::residuals::draw_residuals(
            area,
            &charts::residuals::ResidualChart {
                title,
                label,
                role: role(r),
                tau_s,
                residual_sigma,
            },
        ),
        ChartSpec::Heatmap {
            title,
            n,
            values,
            decimals,
        } => charts::heatmap::draw_heatmap(
            area,
            &charts::heatmap::HeatmapChart {
                title,
                n: *n,
                values,
                decimals: *decimals,
            },
        ),
    }
}

/// The min/max envelope of `values` in `buckets` equal parts: for each part its minimum and
/// maximum in the order they occur, 2·buckets values in all (the values themselves when
/// there are at most 2·buckets). Drawn at spacing duration/(2·buckets), it looks the same as
/// the full series at any width up to `buckets` pixels.
pub fn envelope(values: &[f64], buckets: usize) -> Vec<f64> {
    if values.len() <= 2 * buckets || buckets == 0 {
        return values.to_vec();
    }
    let mut out = Vec::with_capacity(2 * buckets);
    for b in 0..buckets {
        let (start, end) = (
            part_edge(b, values.len(), buckets),
            part_edge(b + 1, values.len(), buckets),
        );
        let part = &values[start..end];
        let (mut lo, mut hi) = (0, 0);
        for (i, v) in part.iter().enumerate() {
            if *v < part[lo] {
                lo = i;
            }
            if *v > part[hi] {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(part[a]);
        out.push(part[b]);
    }
    out
}

/// Where part `b` of `len` values cut into `parts` equal parts starts: ⌊b·len/parts⌋, in u64
/// because b·len passes a 32-bit usize (wasm32) from 2³² (a 5·10⁷-sample series in 86 parts).
pub fn part_edge(b: usize, len: usize, parts: usize) -> usize {
    (b as u64 * len as u64 / parts as u64) as usize
}

#[cfg(test)]
mod nullable_tests {
    use super::*;

    #[test]
    fn a_heatmap_cell_without_a_value_round_trips_through_json_as_null() {
        let spec = ChartSpec::Heatmap {
            title: "t".into(),
            n: 2,
            values: vec![1.0, f64::NAN, f64::NAN, 1.0],
            decimals: 2,
        };
        let json = serde_json::to_string(&spec).unwrap();
        assert!(json.contains("[1.0,null,null,1.0]"), "{json}");
        let back: ChartSpec = serde_json::from_str(&json).unwrap();
        let ChartSpec::Heatmap { values, .. } = back else {
            panic!("a heatmap")
        };
        assert!(values[1].is_nan() && values[0] == 1.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters_svg::SVGBackend;

    #[test]
    fn envelope_keeps_every_bucket_extreme_in_order() {
        let values: Vec<f64> = (0..10_000)
            .map(|i| f64::from((i * 7919) % 1000) - 500.0)
            .collect();
        let env = envelope(&values, 100);
        assert_eq!(env.len(), 200);
        for b in 0..100 {
            let part = &values[b * 100..(b + 1) * 100];
            let lo = part.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = part.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let pair = [env[2 * b], env[2 * b + 1]];
            assert!(pair.contains(&lo) && pair.contains(&hi), "bucket {b}");
            let (ilo, ihi) = (
                part.iter().position(|&v| v == lo).unwrap(),
                part.iter().position(|&v| v == hi).unwrap(),
            );
            assert_eq!(
                pair[0],
                if ilo <= ihi { lo } else { hi },
                "order in bucket {b}"
            );
        }
        assert_eq!(envelope(&values[..150], 100), values[..150].to_vec());
    }

    #[test]
    fn every_kind_renders_from_json() {
        let specs = [
            r#"{"kind":"timeseries","title":"T","t0_s":0,"dt_s":0.1,"series":[{"label":"gyro 1","role":"gyro:0","values":[1,2,3]}]}"#,
            r#"{"kind":"allan","title":"A","unit":"°/h","curves":[{"label":"k","role":"kalman","tau_s":[1,2,4],"adev":[3,2,1],"lo":[2.5,1.5,0.5],"hi":[3.5,2.5,1.5]}],"guides":[{"slope":-0.5,"tau_s":1,"value":3,"label":"−½ ARW"}]}"#,
            r#"{"kind":"psd","title":"P","unit":"°/s/√Hz","curves":[{"label":"g","role":"gyro:1","freq_hz":[1,2,3],"density":[0.1,0.1,0.1]}],"levels":[{"value":0.1,"label":"0.1","role":"theory"}]}"#,
            r#"{"kind":"freqresp","title":"F","curves":[{"label":"K","role":"kalman","freq_hz":[1,10,100],"magnitude_db":[0,-1,-6],"bandwidth_hz":40}]}"#,
            r#"{"kind":"covtrace","title":"C","dt_s":0.01,"p_unit":"(°/s)²","p":[{"label":"P11","role":"series:0","values":[1,2,3]}],"k":[{"label":"K1","role":"series:0","values":[0.5,0.4,0.4]}]}"#,
            r#"{"kind":"theory","title":"Th","curves":[{"rho":-0.1,"n":[1,2,3],"rf":[1,1.5,1.9]}]}"#,
            r#"{"kind":"heatmap","title":"H","n":2,"values":[1,0.3,0.3,1],"decimals":2}"#,
            r#"{"kind":"residuals","title":"R","label":"g","role":"gyro:0","tau_s":[0.1,0.2,0.4],"residual_sigma":[0.5,-1,2.5]}"#,
        ];
        for json in specs {
            let spec: ChartSpec = serde_json::from_str(json).unwrap();
            let mut svg = String::new();
            {
                let area = SVGBackend::with_string(&mut svg, (640, 360)).into_drawing_area();
                render(&area, &spec).unwrap();
                area.present().unwrap();
            }
            let title = serde_json::from_str::<serde_json::Value>(json).unwrap()["title"]
                .as_str()
                .unwrap()
                .to_string();
            // plotters-svg writes text content on its own line.
            let flat = svg.replace('\n', "");
            assert!(
                flat.contains(&format!(">{title}</text>")),
                "{json}: title not drawn"
            );
        }
    }

    #[test]
    fn role_names() {
        assert_eq!(role("gyro:3"), Role::Gyro(3));
        assert_eq!(role("kalman"), Role::Kalman);
        assert_eq!(role("optimal"), Role::Optimal);
        assert_eq!(role("series:2"), Role::Series(2));
    }
}
