//! Machine-readable outputs in scene units. Their formats are documented in
//! the README and kept stable: scripts outside the project read them.

pub mod plan_json;
pub mod plan_text;
pub mod summary;
pub mod trace;
