//! Why an airframe could not be analysed.

/// An airframe that cannot be built or solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AirframeError {
    #[error("the airframe has no mass configuration `{name}` (it has: {known})")]
    UnknownConfig { name: String, known: String },
    #[error("beam `{beam}`: {what}")]
    Section { beam: String, what: String },
    #[error("configuration `{config}`: {what}")]
    Config { config: String, what: String },
    #[error("the stick model is not connected: {0}")]
    Disconnected(String),
    #[error("the airframe has no mass")]
    NoMass,
    #[error("modal analysis failed: {0}")]
    Numerical(String),
    #[error("modal airframe: {0}")]
    Modal(String),
}
