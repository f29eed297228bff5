//! Where a result comes from: the build that computed it, the SIMD path its
//! linear algebra took, and a hash of the inputs that decide it. Shard files
//! carry all three so that `lgnc merge` can refuse shards of different runs.
//!
//! Input: the loaded sources and the options that change results. Output:
//! strings. Invariant: equal inputs give equal strings on every machine
//! (the hash reads bytes only, never paths or times).

use sha2::{Digest, Sha256};

use crate::source::SourceMap;

/// `lgnc VERSION (COMMIT)`: the commit the binary was built from, with
/// `-modified` when its sources differed from it (see `build.rs`).
pub fn build_id() -> String {
    format!(
        "lgnc {} ({})",
        env!("CARGO_PKG_VERSION"),
        env!("LGNC_COMMIT")
    )
}

/// The SIMD path faer's kernels (and glibc's FMA variants of `exp`, `pow`
/// and friends) take on this machine: `x86-64-v3` (AVX2 + FMA) or
/// `x86-64` without, or the architecture's name elsewhere. Machines on
/// different paths may round differently in the last bits.
pub fn cpu_path() -> String {
    #[cfg(target_arch = "x86_64")]
    {
        match pulp::x86::V3::try_new() {
            Some(_) => "x86-64-v3".to_string(),
            None => "x86-64".to_string(),
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        std::env::consts::ARCH.to_string()
    }
}

/// `sha256:` + the hex SHA-256 of every loaded file's bytes (in load order,
/// each preceded by its length) and of `options`, the settings that change
/// results (each preceded by its length too, so no two lists collide).
pub fn study_hash(sources: &SourceMap, options: &[&str]) -> String {
    let mut h = Sha256::new();
    h.update(b"lgnc-study-hash-1\0");
    for id in sources.ids() {
        let text = sources.file(id).text.as_bytes();
        h.update((text.len() as u64).to_le_bytes());
        h.update(text);
    }
    for o in options {
        h.update((o.len() as u64).to_le_bytes());
        h.update(o.as_bytes());
    }
    let digest = h.finalize();
    let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
    format!("sha256:{hex}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hash_follows_bytes_and_options_not_names() {
        let mut a = SourceMap::new();
        a.add("a.lgn", None, "study s {}".to_string());
        let mut b = SourceMap::new();
        b.add("elsewhere/b.lgn", None, "study s {}".to_string());
        assert_eq!(study_hash(&a, &["sweep"]), study_hash(&b, &["sweep"]));
        assert_ne!(study_hash(&a, &["sweep"]), study_hash(&a, &["opt"]));
        assert_ne!(study_hash(&a, &["ab", "c"]), study_hash(&a, &["a", "bc"]));
        let mut c = SourceMap::new();
        c.add("a.lgn", None, "study s { }".to_string());
        assert_ne!(study_hash(&a, &[]), study_hash(&c, &[]));
        assert!(study_hash(&a, &[]).starts_with("sha256:"));
        assert_eq!(study_hash(&a, &[]).len(), 7 + 64);
    }

    #[test]
    fn the_build_names_its_commit() {
        assert!(build_id().starts_with("lgnc "), "{}", build_id());
        assert!(!cpu_path().is_empty());
    }
}
