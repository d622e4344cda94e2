//! `marsim config`: the complete resolved configuration as TOML.

use anyhow::Result;

use crate::args::ConfigArgs;
use crate::load::resolve;

pub fn config(a: &ConfigArgs) -> Result<()> {
    let cfg = resolve(&a.source)?;
    cfg.validate()?;
    print!("{}", cfg.to_toml()?);
    Ok(())
}
