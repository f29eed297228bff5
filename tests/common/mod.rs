//! Helpers shared by the integration tests.

/// A small deterministic generator (SplitMix64), so that runs are reproducible.
#[allow(dead_code)] // not every test binary draws random numbers
pub struct Rng(pub u64);
#[allow(dead_code)]
impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.next()).exp()
    }
}

/// Runs the `lgnc` binary in the crate root without colour: (exit code, stdout, stderr).
#[allow(dead_code)] // not every test binary runs the CLI
pub fn lgnc(args: &[&str]) -> (i32, String, String) {
    lgnc_in(std::path::Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

/// [`lgnc`] with `dir` as the working directory.
#[allow(dead_code)]
pub fn lgnc_in(dir: &std::path::Path, args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lgnc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("lgnc runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs the Python oracle `tests/oracles/<script>` on `input` (written to a
/// temporary JSON file) and parses the JSON it prints. `None`, after a loud
/// SKIPPED naming `what`, when Python or the oracle's packages (exit 77) are
/// missing; a failure under `LGNC_REQUIRE_ORACLES`.
#[allow(dead_code)] // not every test binary has an oracle
pub fn python_oracle(
    script: &str,
    input: &serde_json::Value,
    what: &str,
) -> Option<serde_json::Value> {
    let dir = std::env::temp_dir().join(format!("lgnc-oracle-{script}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("input.json");
    std::fs::write(&file, input.to_string()).expect("write oracle input");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/oracles")
        .join(script);
    let out = std::process::Command::new("python3")
        .arg(&path)
        .arg(&file)
        .output();
    let _ = std::fs::remove_dir_all(&dir);
    let why = match out {
        Ok(o) if o.status.success() => {
            return Some(serde_json::from_slice(&o.stdout).expect("oracle prints JSON"))
        }
        Ok(o) if o.status.code() == Some(77) => {
            format!(
                "its packages are missing: {}",
                String::from_utf8_lossy(&o.stderr).trim()
            )
        }
        Ok(o) => panic!(
            "the {what} oracle failed: {}",
            String::from_utf8_lossy(&o.stderr)
        ),
        Err(e) => format!("python3 could not be run ({e})"),
    };
    eprintln!("SKIPPED: {what} cross-check: {why}");
    assert!(
        std::env::var_os("LGNC_REQUIRE_ORACLES").is_none(),
        "the {what} oracle is required when LGNC_REQUIRE_ORACLES is set ({why})"
    );
    None
}

/// Every file under `dir` (recursively) whose name ends in `.ext`, sorted.
#[allow(dead_code)] // not every test binary walks the tree
pub fn files_with_ext(dir: &std::path::Path, ext: &str) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for p in rd.flatten().map(|e| e.path()) {
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == ext) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}
