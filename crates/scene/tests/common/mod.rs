pub mod png;
pub mod writer;
