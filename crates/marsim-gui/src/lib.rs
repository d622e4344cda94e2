//! # marsim-gui
//!
//! The interactive window of marsim, after the simulator of Maeda (1999),
//! section 4.1: the field, a bar graph of each agent's energy and gains, a
//! time-scale graph of fitness and the map creation rate, the Start, Pause,
//! Step, End and Restart buttons, and a slider for almost every parameter.
//! It only draws the model: it never draws the model's random numbers, so
//! with no slider touched it follows `marsim run` exactly, and every live
//! change is stamped so that `marsim run --events` can replay a session.

mod app;
mod batch;
mod edit_view;
mod editor;
mod export;
mod field;
mod files;
mod graphs;
mod inspect;
#[cfg(not(target_arch = "wasm32"))]
mod launch;
mod page;
mod params;
mod replay;
mod session;
mod states;
mod traces;

pub use app::{Autopilot, MarsimApp, parse_seed};
pub use edit_view::{EditView, Tool};
pub use export::{ExportError, config_and_events, summary_json, timeseries_csv};
pub use field::{FieldView, PINK, WALL, agent_screen_pos, energy_colour, pick};
pub use files::{Inbox, Opened, Wanted};
pub use inspect::describe;
#[cfg(not(target_arch = "wasm32"))]
pub use launch::{GuiError, Report, run, run_session};
pub use page::{PageRun, page_run};
pub use params::GROUPS;
pub use replay::Replay;
pub use session::{RunState, Session, Speed};
pub use traces::{Spread, Traces};
