//! The whole thesis study — `lgnc report -j 2` on `examples/thesis` (19
//! studies, about 7 000 landings of the flexible A220) — as a user runs it,
//! on two threads whatever the machine. One run takes a minute or two, so
//! this bench uses divan, which allows a few single-run samples; criterion
//! needs ten. Run with `cargo bench --bench study`.

use std::path::Path;
use std::process::Command;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn thesis_report_two_threads() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("lgnc-bench-study-{}", std::process::id()));
    let run = Command::new(env!("CARGO_BIN_EXE_lgnc"))
        .current_dir(root)
        .args(["report", "examples/thesis", "-q", "-j", "2", "-o"])
        .arg(out.join("thesis-reproduction.md"))
        .output()
        .expect("lgnc runs");
    assert!(
        run.status.success(),
        "lgnc report failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let _ = std::fs::remove_dir_all(&out);
}
