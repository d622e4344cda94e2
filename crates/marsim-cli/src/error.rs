//! Exit codes: 2 for input the user can mend (flags, keys, values, files
//! that do not parse), 130 for a run stopped by Ctrl-C (as a shell counts
//! SIGINT), 1 for everything else (a disk that fails).

use marsim_core::ConfigError;

/// Input the user gave that cannot be used.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct InputError(pub String);

/// A run stopped by Ctrl-C, having saved what it says.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);

/// The exit status for `e`.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if e.chain().any(|c| c.is::<Interrupted>()) {
        return 130;
    }
    let is_input = e
        .chain()
        .any(|c| c.is::<InputError>() || c.is::<ConfigError>());
    if is_input { 2 } else { 1 }
}

/// Shorthand for an input error.
pub fn input(msg: impl Into<String>) -> anyhow::Error {
    InputError(msg.into()).into()
}
