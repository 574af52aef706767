//! The subcommands.

pub mod compare;
pub mod inspect;
pub mod report;
pub mod run;
