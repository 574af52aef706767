//! The subcommands.

pub mod bench;
pub mod check;
pub mod compare;
pub mod inspect;
pub mod report;
pub mod run;
pub mod srdf;
pub mod sweep;
