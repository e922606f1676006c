//! Reference solutions and data the tests and validation compare against.

pub mod exact_riemann;
pub mod martin_moyce;
pub mod table;
