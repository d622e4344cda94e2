//! The one error type of configuration: it names the key, the value and what
//! is allowed, so a user can mend the input without reading the source.

/// A configuration that cannot be run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A value outside what the model accepts.
    #[error("invalid value for `{key}`: {value} (allowed: {allowed})")]
    Invalid {
        /// Dotted path of the key, e.g. `learning.e_low`.
        key: String,
        /// The value as given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// Text that is not TOML, or TOML that does not fit the schema.
    #[error("`{key}`: {message}")]
    Parse {
        /// Dotted path of the key where parsing failed (`.` for the root).
        key: String,
        /// What the parser said.
        message: String,
    },
}

impl ConfigError {
    /// An [`ConfigError::Invalid`] for `key`.
    pub fn invalid(
        key: impl Into<String>,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// The dotted key the error is about.
    pub fn key(&self) -> &str {
        match self {
            Self::Invalid { key, .. } | Self::Parse { key, .. } => key,
        }
    }
}
