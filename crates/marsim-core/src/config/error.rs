//! The one error type of configuration: it names the key, the value and what
//! is allowed, so a user can mend the input without reading the source.

/// A configuration that cannot be run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A value outside what the model accepts, of the wrong type, or a key
    /// the schema does not have.
    #[error("invalid value for `{key}`: {value} (allowed: {allowed})")]
    Invalid {
        /// Dotted path of the key, e.g. `learning.e_low`.
        key: String,
        /// The value as given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A key the file's schema does not have, with the known key most like
    /// it, or else the keys allowed.
    #[error("unknown key `{key}`{}", match suggestion {
        Some(s) => format!("; did you mean `{s}`?"),
        None => format!(" (allowed: {allowed})"),
    })]
    UnknownKey {
        /// Dotted path of the key, as given.
        key: String,
        /// The known key most like it, if one is alike enough.
        suggestion: Option<String>,
        /// What is allowed there.
        allowed: String,
    },
    /// Text that is not TOML at all. The message is the parser's report:
    /// the line and column, then the line itself with a caret, on separate
    /// lines. No key is named: there is none yet.
    #[error("{message}")]
    Syntax {
        /// What the parser said, over several lines.
        message: String,
    },
    /// A value that TOML cannot hold (a seed above `i64::MAX`); validation
    /// rejects such values first.
    #[error("cannot write the configuration as TOML: {message}")]
    Encode {
        /// What the encoder said.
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
            // An empty value is shown as one (`--set learning.e_low=`).
            value: Some(value.to_string())
                .filter(|v| !v.trim().is_empty())
                .unwrap_or_else(|| "\"\" (empty)".into()),
            allowed: allowed.into(),
        }
    }

    /// The dotted key the error is about; empty for a syntax error, which
    /// is about no key.
    pub fn key(&self) -> &str {
        match self {
            Self::Invalid { key, .. } | Self::UnknownKey { key, .. } => key,
            Self::Syntax { .. } | Self::Encode { .. } => "",
        }
    }

    pub(crate) fn encode(e: impl ToString) -> Self {
        Self::Encode {
            message: e.to_string(),
        }
    }
}
