//! Exit codes: 2 for input the user can mend (flags, keys, values, files
//! that do not parse), 130 for a run stopped by Ctrl-C (as a shell counts
//! SIGINT), 1 for everything else (a disk that fails).

use std::path::Path;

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

/// The error for an output directory that cannot be made: it names the
/// path the user gave (not our hidden staging name) and the reason.
pub fn unwritable(target: &Path, e: &std::io::Error) -> anyhow::Error {
    unwritable_as(
        "--out",
        "a directory marsim can create and write",
        target,
        e,
    )
}

/// The error for `flag`'s path `target` that cannot be written (`allowed`
/// says what it must be), naming the file in the way when there is one.
pub fn unwritable_as(
    flag: &str,
    allowed: &str,
    target: &Path,
    e: &std::io::Error,
) -> anyhow::Error {
    // The nearest ancestor that exists: a file there (`/dev/null/x`) is
    // the reason, whatever the system's word for it.
    let blocker = target
        .ancestors()
        .skip(1)
        .find(|a| a.exists())
        .filter(|a| !a.is_dir());
    let why = match blocker {
        Some(a) => format!("{} is not a directory", a.display()),
        None => e.to_string(),
    };
    input(format!(
        "invalid value for `{flag}`: {} (allowed: {allowed}; here: {why})",
        target.display()
    ))
}
