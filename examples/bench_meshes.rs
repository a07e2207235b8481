//! Writes the generated meshes of the benchmark scenes (`assets/bench/*.toml`) into
//! `assets/bench/generated/` (git-ignored); see `kappa::bench_meshes`.
//!
//! `cargo run --release --example bench_meshes -- [OUT_DIR]`

use clap::Parser;
use std::path::PathBuf;

/// Writes the benchmark scenes' generated meshes.
#[derive(Parser, Debug)]
struct Args {
    /// The folder to write into (default: assets/bench/generated).
    #[arg(value_name = "OUT_DIR")]
    dir: Option<PathBuf>,
}

fn main() -> std::process::ExitCode {
    let dir =
        Args::parse().dir.unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/bench/generated"));
    match kappa::bench_meshes::write_all(&dir) {
        Ok(files) => {
            for (path, vertices, triangles) in files {
                println!("{}: {vertices} vertices, {triangles} triangles", path.display());
            }
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bench_meshes: cannot write into {}: {e}", dir.display());
            std::process::ExitCode::FAILURE
        }
    }
}
