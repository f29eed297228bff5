//! Shard files → the reports a single run gives.
//!
//! Input: the text of `--shard K/N` files (a [`ShardHeader`] line, one line
//! per point or start, an `end` line). Output: the merged [`OptReport`]s and
//! [`SweepReport`]s in the run's study order, or a sentence saying what is
//! missing or inconsistent. Invariant: a merge succeeds only for a complete,
//! consistent set — the same format, command, study hash, build and N in
//! every header, each K exactly once, each header owning the slice
//! [`Shard::slice`] gives it, every point or start exactly once — and then
//! equals the single run's document byte for byte, because every line holds
//! the same numbers a single run computes and they survive the JSON round
//! trip exactly.

use std::collections::BTreeMap;

use super::report::{aggregate_starts, ShardHeader, ShardStudy, ShardUnit, SHARD_FORMAT};
use super::{OptReport, PointReport, RunReport, Shard, ShardLine, SweepReport};

/// A shard file read as far as it is whole.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedShard {
    pub header: ShardHeader,
    /// The point and start lines, in file order.
    pub lines: Vec<ShardLine>,
    /// The `end` line's count, when the shard is complete.
    pub end: Option<usize>,
    /// Bytes of the text that are whole, valid lines (a resumed run keeps
    /// these and drops the rest).
    pub valid_bytes: usize,
    /// The first line that is not whole or not valid: its 1-based number
    /// and why.
    pub bad_line: Option<(usize, String)>,
}

/// A complete shard file.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardFile {
    /// How the file is named in messages.
    pub name: String,
    pub header: ShardHeader,
    pub lines: Vec<ShardLine>,
}

/// The merged reports and what the merge noticed without refusing.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    pub opt: Vec<OptReport>,
    pub sweep: Vec<SweepReport>,
    pub warnings: Vec<String>,
}

/// Reads the whole, valid lines of a shard file's text: the header, then
/// result lines, up to the first line that is truncated (no newline) or
/// does not parse, or up to `end`. `None` when the first line is not a
/// header.
pub fn parse_shard(text: &str) -> Result<ParsedShard, String> {
    let mut pos = 0;
    let mut number = 0;
    let mut header = None;
    let mut lines = Vec::new();
    let mut end = None;
    let mut bad_line = None;
    while pos < text.len() {
        number += 1;
        let Some(len) = text[pos..].find('\n') else {
            bad_line = Some((number, "the line is cut short, with no newline".to_string()));
            break;
        };
        let raw = &text[pos..pos + len];
        let line = match serde_json::from_str::<ShardLine>(raw) {
            Ok(l) => l,
            Err(e) => {
                bad_line = Some((number, format!("not a shard line: {e}")));
                break;
            }
        };
        match (line, header.is_some(), end.is_some()) {
            (_, _, true) => {
                bad_line = Some((number, "a line after the `end` line".to_string()));
                break;
            }
            (ShardLine::Header(h), false, _) => header = Some(h),
            (_, false, _) => {
                return Err(format!(
                    "line {number} is not a shard header; a shard file starts with one \
                     (written by `lgnc sweep/opt --shard` of this version)"
                ))
            }
            (ShardLine::Header(_), true, _) => {
                bad_line = Some((number, "a second header".to_string()));
                break;
            }
            (ShardLine::End { lines: n }, true, _) => end = Some(n),
            (l, true, _) => lines.push(l),
        }
        pos += len + 1;
    }
    let header = header.ok_or_else(|| match &bad_line {
        Some((n, why)) => format!(
            "line {n} is not a shard header ({why}); a shard file starts with one \
             (written by `lgnc sweep/opt --shard` of this version)"
        ),
        None => "the file is empty; a shard file starts with a header line".to_string(),
    })?;
    Ok(ParsedShard {
        header,
        lines,
        end,
        valid_bytes: pos,
        bad_line,
    })
}

impl ParsedShard {
    /// The shard as a complete file, or why it is not one.
    pub fn into_complete(self, name: &str) -> Result<ShardFile, String> {
        let h = &self.header;
        let rerun = format!(
            "rerun it (`--shard {}/{} --resume`) and merge again",
            h.k, h.n
        );
        if let Some((n, why)) = &self.bad_line {
            return Err(format!("`{name}` line {n}: {why}; {rerun}"));
        }
        match self.end {
            None => Err(format!(
                "`{name}` (shard {}/{}) is incomplete: it has no `end` line, so its run was \
                 interrupted; {rerun}",
                h.k, h.n
            )),
            Some(n) if n != self.lines.len() => Err(format!(
                "`{name}`: its `end` line counts {n} lines but {} precede it; {rerun}",
                self.lines.len()
            )),
            Some(_) => Ok(ShardFile {
                name: name.to_string(),
                header: self.header,
                lines: self.lines,
            }),
        }
    }
}

/// Merges complete shard files (given in any order) into the reports of the
/// single run; refuses an incomplete or inconsistent set, naming what is
/// missing or which files disagree.
pub fn merge_shards(files: &[ShardFile]) -> Result<Merged, String> {
    let first = files.first().ok_or("no shard files given")?;
    let mut warnings = Vec::new();
    for f in files {
        agree(first, f)?;
        if f.header.cpu != first.header.cpu {
            warnings.push(format!(
                "`{}` ran on `{}` and `{}` on `{}`: the last bits of results may differ from \
                 a single run on either",
                first.name, first.header.cpu, f.name, f.header.cpu
            ));
        }
    }
    let n = first.header.n;
    let mut by_k: BTreeMap<usize, &ShardFile> = BTreeMap::new();
    for f in files {
        if let Some(other) = by_k.insert(f.header.k, f) {
            return Err(format!(
                "shard {}/{n} is given twice: `{}` and `{}`",
                f.header.k, other.name, f.name
            ));
        }
        owns_its_slice(f)?;
    }
    let missing: Vec<String> = (1..=n)
        .filter(|k| !by_k.contains_key(k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        let (noun, verb) = if missing.len() == 1 {
            ("shard", "is")
        } else {
            ("shards", "are")
        };
        return Err(format!(
            "the set is incomplete: {noun} {} {verb} missing; merge the output of every shard",
            list(&missing)
        ));
    }
    let lines: Vec<&ShardLine> = by_k.values().flat_map(|f| &f.lines).collect();
    let (opt, sweep) = assemble(&first.header.studies, &lines)?;
    Ok(Merged {
        opt,
        sweep,
        warnings,
    })
}

/// The first few items of a list, comma-separated.
fn list(items: &[String]) -> String {
    let shown: Vec<&str> = items.iter().take(8).map(String::as_str).collect();
    let more = items.len().saturating_sub(shown.len());
    if more > 0 {
        format!("{} and {more} more", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

/// Whether two shards come from the same run (all but K, slices and CPU).
fn agree(a: &ShardFile, b: &ShardFile) -> Result<(), String> {
    let (x, y) = (&a.header, &b.header);
    let differ = |what: &str, u: &str, v: &str| {
        Err(format!(
            "`{}` and `{}` are not shards of one run: {what} differ (`{u}` against `{v}`)",
            a.name, b.name
        ))
    };
    if x.format != y.format || x.format != SHARD_FORMAT {
        return differ(
            "their file formats",
            &x.format.to_string(),
            &y.format.to_string(),
        );
    }
    if x.build != y.build {
        return differ("the lgnc builds that ran them", &x.build, &y.build)
            .map_err(|e| format!("{e}; rerun every shard with one build"));
    }
    if x.study_hash != y.study_hash {
        return differ(
            "the study files or options (study hash)",
            &x.study_hash,
            &y.study_hash,
        );
    }
    if x.command != y.command {
        return differ("their commands", &x.command, &y.command);
    }
    if x.n != y.n {
        return differ("their shard counts N", &x.n.to_string(), &y.n.to_string());
    }
    // Everything but this shard's slice.
    let plan = |h: &ShardHeader| -> Vec<ShardStudy> {
        h.studies
            .iter()
            .map(|s| ShardStudy {
                start: 0,
                end: 0,
                ..s.clone()
            })
            .collect()
    };
    if plan(x) != plan(y) {
        return differ("their studies", &names(&x.studies), &names(&y.studies));
    }
    Ok(())
}

fn names(studies: &[ShardStudy]) -> String {
    let v: Vec<String> = studies
        .iter()
        .map(|s| format!("{} ({})", s.name, s.total))
        .collect();
    v.join(", ")
}

/// Whether a shard's header claims the slice K/N owns of each study, and
/// its lines are exactly that slice, each once.
fn owns_its_slice(f: &ShardFile) -> Result<(), String> {
    let shard = Shard {
        k: f.header.k,
        n: f.header.n,
    };
    if shard.k == 0 || shard.k > shard.n {
        return Err(format!(
            "`{}`: shard {}/{} is not a shard",
            f.name, shard.k, shard.n
        ));
    }
    let mut seen: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    for l in &f.lines {
        let (study, unit, index) = match l {
            ShardLine::Point { study, index, .. } => (study, ShardUnit::Point, *index),
            ShardLine::Start { study, index, .. } => (study, ShardUnit::Start, *index),
            _ => continue,
        };
        let Some(s) = f
            .header
            .studies
            .iter()
            .find(|s| s.name == *study && s.unit == unit)
        else {
            return Err(format!(
                "`{}` has a line of `{study}`, which its header does not list",
                f.name
            ));
        };
        if !(s.start..s.end).contains(&index) {
            return Err(format!(
                "`{}` has {} {index} of `{study}`, outside its slice {}..{}",
                f.name,
                what(unit),
                s.start,
                s.end
            ));
        }
        seen.entry(study.as_str()).or_default().push(index);
    }
    for s in &f.header.studies {
        let want = shard.slice(s.total);
        if (s.start, s.end) != (want.start, want.end) {
            return Err(format!(
                "`{}` claims {}s {}..{} of `{}`, but shard {}/{} owns {}..{}",
                f.name,
                what(s.unit),
                s.start,
                s.end,
                s.name,
                shard.k,
                shard.n,
                want.start,
                want.end
            ));
        }
        let mut got = seen.remove(s.name.as_str()).unwrap_or_default();
        got.sort_unstable();
        if got != want.clone().collect::<Vec<_>>() {
            return Err(format!(
                "`{}` does not hold each {} {}..{} of `{}` exactly once",
                f.name,
                what(s.unit),
                want.start,
                want.end,
                s.name
            ));
        }
    }
    Ok(())
}

fn what(unit: ShardUnit) -> &'static str {
    match unit {
        ShardUnit::Point => "point",
        ShardUnit::Start => "start",
    }
}

/// Puts every study's lines in index order and aggregates them as a single
/// run does, studies in run order.
fn assemble(
    studies: &[ShardStudy],
    lines: &[&ShardLine],
) -> Result<(Vec<OptReport>, Vec<SweepReport>), String> {
    let mut opt = Vec::new();
    let mut sweep = Vec::new();
    for s in studies {
        match s.unit {
            ShardUnit::Point => sweep.push(sweep_of(s, lines)?),
            ShardUnit::Start => opt.push(starts_of(s, lines)?),
        }
    }
    Ok((opt, sweep))
}

fn sweep_of(s: &ShardStudy, lines: &[&ShardLine]) -> Result<SweepReport, String> {
    let shape = s.shape.clone().unwrap_or_default();
    let mut points: BTreeMap<usize, &PointReport> = BTreeMap::new();
    for l in lines {
        if let ShardLine::Point {
            study,
            variables,
            shape: line_shape,
            index,
            point,
            ..
        } = l
        {
            if *study != s.name {
                continue;
            }
            if *variables != s.variables || *line_shape != shape {
                return Err(format!("shards of sweep `{}` disagree on its grid", s.name));
            }
            points.insert(*index, point);
        }
    }
    complete(s, points.len())?;
    Ok(SweepReport {
        name: s.name.clone(),
        variables: s.variables.clone(),
        shape,
        points: points.into_values().cloned().collect(),
        interrupted: false,
    })
}

fn starts_of(s: &ShardStudy, lines: &[&ShardLine]) -> Result<OptReport, String> {
    let method = s.method.clone().unwrap_or_default();
    let mut runs: BTreeMap<usize, &RunReport> = BTreeMap::new();
    for l in lines {
        if let ShardLine::Start {
            study,
            method: line_method,
            variables,
            index,
            run,
            ..
        } = l
        {
            if *study != s.name {
                continue;
            }
            if *line_method != method || *variables != s.variables {
                return Err(format!(
                    "shards of study `{}` disagree on its method",
                    s.name
                ));
            }
            runs.insert(*index, run);
        }
    }
    complete(s, runs.len())?;
    let runs: Vec<RunReport> = runs.into_values().cloned().collect();
    Ok(aggregate_starts(
        &s.name,
        &method,
        &s.variables,
        &s.bounds,
        &runs,
    ))
}

fn complete(s: &ShardStudy, have: usize) -> Result<(), String> {
    if have == s.total {
        Ok(())
    } else {
        Err(format!(
            "`{}` is incomplete: {} of its {} {}s missing",
            s.name,
            s.total - have,
            s.total,
            what(s.unit)
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Map;

    fn header(k: usize, n: usize, total: usize) -> ShardHeader {
        let r = Shard { k, n }.slice(total);
        ShardHeader {
            format: SHARD_FORMAT,
            command: "sweep".into(),
            study_hash: "sha256:00".into(),
            build: "lgnc test".into(),
            cpu: "test".into(),
            k,
            n,
            studies: vec![ShardStudy {
                name: "g".into(),
                unit: ShardUnit::Point,
                total,
                variables: vec!["x".into()],
                bounds: Vec::new(),
                shape: Some(vec![total]),
                method: None,
                start: r.start,
                end: r.end,
            }],
        }
    }

    fn point(index: usize, total: usize) -> ShardLine {
        let mut parameters = Map::new();
        parameters.insert("x".into(), super::super::json_number(index as f64 * 0.1));
        ShardLine::Point {
            study: "g".into(),
            variables: vec!["x".into()],
            shape: vec![total],
            index,
            total,
            point: PointReport {
                parameters,
                cost: Some(1.0 / (index as f64 + 3.0)),
                infeasible: None,
                shortfall: None,
                constraints: Vec::new(),
                critical: None,
                metrics: None,
                cases: Vec::new(),
            },
        }
    }

    fn text(k: usize, n: usize, total: usize) -> String {
        let r = Shard { k, n }.slice(total);
        let mut lines = vec![ShardLine::Header(header(k, n, total))];
        lines.extend(r.clone().map(|i| point(i, total)));
        lines.push(ShardLine::End { lines: r.len() });
        lines
            .iter()
            .map(|l| serde_json::to_string(l).expect("json") + "\n")
            .collect()
    }

    fn file(k: usize, n: usize, total: usize) -> ShardFile {
        parse_shard(&text(k, n, total))
            .expect("parses")
            .into_complete(&format!("s{k}"))
            .expect("complete")
    }

    #[test]
    fn any_order_of_a_complete_set_merges_to_the_grid() {
        let files: Vec<ShardFile> = [3, 1, 4, 2].iter().map(|&k| file(k, 4, 7)).collect();
        let m = merge_shards(&files).expect("merges");
        let costs: Vec<f64> = m.sweep[0].points.iter().filter_map(|p| p.cost).collect();
        let want: Vec<f64> = (0..7).map(|i| 1.0 / (i as f64 + 3.0)).collect();
        assert_eq!(costs, want);
        assert!(m.warnings.is_empty());
    }

    #[test]
    fn every_split_up_to_64_merges_in_any_order() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        for total in [1, 5, 9, 40] {
            let want = merge_shards(&[file(1, 1, total)]).expect("one shard");
            for n in 1..=64 {
                let mut files: Vec<ShardFile> = (1..=n).map(|k| file(k, n, total)).collect();
                for i in (1..files.len()).rev() {
                    seed ^= seed << 13;
                    seed ^= seed >> 7;
                    seed ^= seed << 17;
                    files.swap(i, (seed % (i as u64 + 1)) as usize);
                }
                assert_eq!(
                    merge_shards(&files).as_ref(),
                    Ok(&want),
                    "{total} points in {n}"
                );
            }
        }
    }

    #[test]
    fn empty_slices_are_shards_too() {
        // 9 shards of 3 points: six of them own nothing, yet each is needed.
        let files: Vec<ShardFile> = (1..=9).map(|k| file(k, 9, 3)).collect();
        assert_eq!(
            merge_shards(&files).expect("merges").sweep[0].points.len(),
            3
        );
        let e = merge_shards(&files[1..]).expect_err("one missing");
        assert!(e.contains("shard 1/9 is missing"), "{e}");
    }

    #[test]
    fn duplicates_and_foreign_shards_are_refused() {
        let e = merge_shards(&[file(1, 2, 5), file(1, 2, 5)]).expect_err("twice");
        assert!(e.contains("shard 1/2 is given twice"), "{e}");
        let mut other = file(2, 2, 5);
        other.header.study_hash = "sha256:ff".into();
        let e = merge_shards(&[file(1, 2, 5), other]).expect_err("other study");
        assert!(e.contains("study hash"), "{e}");
        let mut other = file(2, 2, 5);
        other.header.build = "lgnc other".into();
        let e = merge_shards(&[file(1, 2, 5), other]).expect_err("other build");
        assert!(e.contains("builds"), "{e}");
        let mut other = file(2, 2, 5);
        other.header.cpu = "elsewhere".into();
        let m = merge_shards(&[file(1, 2, 5), other]).expect("a different CPU only warns");
        assert_eq!(m.warnings.len(), 1);
    }

    #[test]
    fn a_cut_file_keeps_its_whole_lines_and_is_not_complete() {
        let t = text(1, 1, 4);
        let cut = &t[..t.len() - 20];
        let p = parse_shard(cut).expect("header");
        assert!(p.end.is_none());
        assert_eq!(
            p.lines.len(),
            4,
            "the end line was cut, the points are whole"
        );
        assert!(t[..p.valid_bytes].ends_with('\n'));
        assert!(p.bad_line.is_some());
        let e = p.into_complete("cut").expect_err("incomplete");
        assert!(e.contains("cut short") && e.contains("--resume"), "{e}");
        let lines: Vec<&str> = t.lines().collect();
        let no_end = lines[..lines.len() - 1].join("\n") + "\n";
        let e = parse_shard(&no_end)
            .expect("header")
            .into_complete("no-end")
            .expect_err("no end");
        assert!(e.contains("interrupted"), "{e}");
        assert!(parse_shard("{\"kind\":\"end\",\"lines\":0}\n").is_err());
    }

    #[test]
    fn a_header_claiming_another_slice_is_refused() {
        let mut f = file(1, 2, 6);
        f.header.studies[0].end = 2;
        let e = merge_shards(&[f, file(2, 2, 6)]).expect_err("wrong slice");
        assert!(e.contains("outside its slice") || e.contains("owns"), "{e}");
    }
}
