//! Single material-point driver (issue 4 replaces this file).

/// Runs a material-point test described by the TOML file at `path`.
pub fn run(path: &std::path::Path) -> anyhow::Result<()> {
    anyhow::bail!(
        "{}: material-point driver arrives with issue 4",
        path.display()
    )
}
