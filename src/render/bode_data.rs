//! A [`Bode`] as data files: CSV (`lgnc bode --csv`) and the JSON document
//! of `lgnc bode --format json`. Magnitudes that are not finite (Q(jω) = 0
//! exactly) are JSON `null`; every other number is as computed.

use serde::Serialize;

use crate::bode::{Bode, Root};

/// CSV: `frequency_hz`, then `NAME_mag_db`, `NAME_phase_deg` per series.
pub fn bode_csv(b: &Bode) -> String {
    let mut s = String::from("frequency_hz");
    for x in &b.series {
        s.push_str(&format!(",{0}_mag_db,{0}_phase_deg", x.name));
    }
    s.push('\n');
    for (i, f) in b.frequency_hz.iter().enumerate() {
        s.push_str(&format!("{f}"));
        for x in &b.series {
            s.push_str(&format!(",{},{}", x.magnitude_db[i], x.phase_deg[i]));
        }
        s.push('\n');
    }
    s
}

/// The JSON document of `lgnc bode --format json`.
pub fn bode_json(b: &Bode) -> BodeReport {
    BodeReport {
        frequency_hz: b.frequency_hz.clone(),
        series: b
            .series
            .iter()
            .map(|x| SeriesReport {
                name: x.name.clone(),
                magnitude_db: x
                    .magnitude_db
                    .iter()
                    .map(|v| v.is_finite().then_some(*v))
                    .collect(),
                phase_deg: x.phase_deg.clone(),
                poles_hz: x.poles.iter().map(|r| r.frequency_hz).collect(),
                zeros_hz: x.zeros.iter().map(|r| r.frequency_hz).collect(),
                poles: x.poles.clone(),
                zeros: x.zeros.clone(),
            })
            .collect(),
    }
}

/// JSON form of a [`Bode`].
#[derive(Debug, Serialize)]
pub struct BodeReport {
    pub frequency_hz: Vec<f64>,
    pub series: Vec<SeriesReport>,
}

/// JSON form of a [`crate::bode::Series`].
#[derive(Debug, Serialize)]
pub struct SeriesReport {
    pub name: String,
    /// dB of kg/s; null where Q(jω) = 0 exactly.
    pub magnitude_db: Vec<Option<f64>>,
    pub phase_deg: Vec<f64>,
    /// Natural frequencies of the poles in Hz, one per real pole or pair.
    pub poles_hz: Vec<f64>,
    /// Natural frequencies of the zeros in Hz, one per real zero or pair.
    pub zeros_hz: Vec<f64>,
    /// The poles with their damping ratios.
    pub poles: Vec<Root>,
    /// The zeros with their damping ratios.
    pub zeros: Vec<Root>,
}
