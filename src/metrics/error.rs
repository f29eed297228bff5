//! Why a record could not be turned into metrics.

/// A record or an option that the metrics cannot be computed from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MetricsError {
    /// Fewer samples than the filters need.
    #[error("the record has {samples} samples; at least {min} are needed ({why})")]
    TooShort {
        samples: usize,
        min: usize,
        why: &'static str,
    },
    /// Channels of one record differ in length.
    #[error("the {what} channels differ in length ({lengths:?} samples)")]
    LengthMismatch {
        what: &'static str,
        lengths: Vec<usize>,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} of the {channel} channel is not finite ({value})")]
    NonFinite {
        channel: &'static str,
        index: usize,
        value: f64,
    },
    /// The sample rate is not a positive finite number.
    #[error("the sample rate {fs_hz} Hz is not a positive finite number")]
    BadSampleRate { fs_hz: f64 },
    /// An option is out of range for this record.
    #[error("option `{name}`: {reason}")]
    BadOption { name: &'static str, reason: String },
    /// The PSD force window reaches past the end of the record.
    #[error(
        "the record lasts {record_s} s but the PSD force window (with its taper) needs {window_s} s; \
         simulate longer or shorten `psd.window`"
    )]
    RecordShorterThanWindow { record_s: f64, window_s: f64 },
    /// The acceleration is already above 10 % of its peak at the first sample.
    #[error(
        "the seat acceleration is above {threshold_g} g (10 % of its peak) from the first sample on, \
         so the onset cannot be timed; start the record at touchdown, where it is zero"
    )]
    OnsetBeforeRecord { threshold_g: f64 },
}
