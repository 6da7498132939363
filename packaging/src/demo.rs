//! The closed-loop demo the main job ends with: fmpy drives dist/SmaPid.fmu and
//! dist/SmaFinger.fmu with both SmaPid strategies, `paper` (Figs. 8-11) and `tracking`, on
//! five steps and a staircase (tests/cosim/closed_loop.py).

use std::path::Path;
use std::process::Command;

use crate::Error;

/// Makes the pinned Python venv (fmpy, matplotlib) exist, then runs the demo script, which
/// writes CSV and PNG files into `out` and prints the markdown table the README shows.
pub fn run_closed_loop(root: &Path, dist: &Path, out: &Path) -> Result<(), Error> {
    run(
        Command::new("bash")
            .arg(root.join("tests/ensure_venv.sh"))
            .current_dir(root),
        "setting up the Python venv (tests/ensure_venv.sh)",
    )?;
    run(
        Command::new(root.join(".venv/bin/python"))
            .arg(root.join("tests/cosim/closed_loop.py"))
            .arg("--dist")
            .arg(dist)
            .arg("--out")
            .arg(out)
            .current_dir(root),
        "running the closed-loop demo (tests/cosim/closed_loop.py)",
    )
}

fn run(command: &mut Command, what: &str) -> Result<(), Error> {
    let status = command.status().map_err(Error::io(what.to_string()))?;
    if status.success() {
        Ok(())
    } else {
        Err(Error::Cargo(format!("{what} failed with {status}")))
    }
}
