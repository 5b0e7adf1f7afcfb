//! What the FMU shows a tool: the one table of variables, the `modelDescription.xml` of each
//! FMI version written from it, and the list of exported functions.

pub mod description;
pub mod exported_functions;
pub mod variables;
