//! `erector merge DIR... --out DIR`: joins shard outputs into the unsharded result.
use crate::batch;
use crate::error::Error;
use crate::output::write_json;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Shard output directories.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Where the merged result goes.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(a: MergeArgs) -> anyhow::Result<()> {
    let mut header: Option<String> = None;
    let mut lines: Vec<(usize, String)> = Vec::new();
    let mut meta: Option<serde_json::Value> = None;
    for d in &a.dirs {
        let p = d.join("runs.csv");
        let text = std::fs::read_to_string(&p)
            .map_err(|e| Error::Input(format!("{}: cannot read: {e}", p.display())))?;
        let m: serde_json::Value = std::fs::read_to_string(d.join("batch.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| {
                Error::Input(format!(
                    "{}: no batch.json: not a montecarlo output",
                    d.display()
                ))
            })?;
        if let Some(prev) = &meta {
            for k in ["scenario_hash", "seed", "runs"] {
                if prev[k] != m[k] {
                    return Err(Error::Input(format!(
                        "{}: {k} {} differs from the first shard's {}",
                        d.display(),
                        m[k],
                        prev[k]
                    ))
                    .into());
                }
            }
        }
        meta.get_or_insert(m);
        let mut it = text.lines();
        let h = it.next().unwrap_or_default().to_string();
        if header.get_or_insert(h.clone()) != &h {
            return Err(Error::Input(format!(
                "{}: its columns differ from the first shard's",
                p.display()
            ))
            .into());
        }
        for l in it {
            let idx: usize = l
                .split(',')
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| Error::Input(format!("{}: bad row '{l}'", p.display())))?;
            lines.push((idx, l.to_string()));
        }
    }
    lines.sort_by_key(|(i, _)| *i);
    if let Some(w) = lines.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(Error::Input(format!("run {} appears in two shards", w[0].0)).into());
    }
    let mut csv = header.unwrap_or_default();
    csv.push('\n');
    for (_, l) in &lines {
        csv.push_str(l);
        csv.push('\n');
    }
    std::fs::create_dir_all(&a.out)?;
    let mut m = meta.unwrap_or_default();
    let expected_runs = m["runs"].as_u64().unwrap_or(0) as usize;
    let summary = batch::write_batch(&a.out, &csv, lines.len() == expected_runs)?;
    m["shard"] = 0.into();
    m["of"] = 1.into();
    write_json(&a.out.join("batch.json"), &m)?;
    let expected = m["runs"].as_u64().unwrap_or(0) as usize;
    println!(
        "merged {} runs ({} expected) from {} shards into {}",
        lines.len(),
        expected,
        a.dirs.len(),
        a.out.display()
    );
    if lines.len() != expected {
        eprintln!(
            "warning: {} of {} runs present: shards are missing",
            lines.len(),
            expected
        );
    }
    let _ = summary;
    Ok(())
}
