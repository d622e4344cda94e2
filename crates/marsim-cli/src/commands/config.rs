//! `marsim config`: the complete resolved configuration as TOML, with what
//! each key means above it on `--explain`, or as a JSON Schema.

use anyhow::Result;

use crate::args::ConfigArgs;
use crate::load::resolve;
use crate::output::print_stdout;

pub fn config(a: &ConfigArgs) -> Result<()> {
    if a.schema {
        return print_stdout(&format!("{}\n", marsim_core::Config::json_schema()));
    }
    let cfg = resolve(&a.source)?;
    crate::load::validate(&cfg, &a.source.set)?;
    let text = if a.explain {
        cfg.to_toml_explained()?
    } else {
        cfg.to_toml()?
    };
    print_stdout(&text)
}
