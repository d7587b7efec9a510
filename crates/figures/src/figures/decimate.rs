//! Reading a trace for a figure: columns (and columns computed from them) decimated by
//! min/max per bucket, so a one-sample peak survives however long the trace.
use std::collections::HashMap;
use std::path::Path;

/// Columns of a trace by name, decimated to about `max_points` rows, streamed through the
/// trace reader (which validates every row). Each bucket of rows gives two: every column's
/// minimum then its maximum (`t_s`: the bucket's first and last time), so the peaks a figure
/// shows are the trace's, placed within one bucket's width (10 ms for a 30 s run). `rows`:
/// the trace's row count where a checked manifest gave it (else the file is counted first).
pub fn read_columns(
    path: &Path,
    names: &[&str],
    max_points: usize,
    rows: Option<usize>,
) -> anyhow::Result<HashMap<String, Vec<f64>>> {
    read_derived(path, names, &[], max_points, rows)
}

/// A column computed from others row by row, before the decimation (so its peaks are its
/// own, not a mix of other columns' bucket extremes): `f` gets the `inputs`' values in order.
pub struct Derived<'a> {
    pub name: &'a str,
    pub inputs: &'a [&'a str],
    pub f: &'a dyn Fn(&[f64]) -> f64,
}

impl<'a> Derived<'a> {
    pub fn new(name: &'a str, inputs: &'a [&'a str], f: &'a dyn Fn(&[f64]) -> f64) -> Self {
        Derived { name, inputs, f }
    }
}

/// As [`read_columns`], with the `derived` columns too (under their names).
pub fn read_derived(
    path: &Path,
    names: &[&str],
    derived: &[Derived],
    max_points: usize,
    rows: Option<usize>,
) -> anyhow::Result<HashMap<String, Vec<f64>>> {
    let rows = match rows {
        Some(n) => n,
        None => crate::trace::count_rows(path)?,
    };
    let mut r = crate::trace::reader::TraceReader::open(path)?;
    let col = |n: &str| {
        r.header
            .iter()
            .position(|h| h == n)
            .ok_or_else(|| anyhow::anyhow!("{}: no column {n}", path.display()))
    };
    let mut seen = std::collections::HashSet::new();
    let idx: Vec<(String, usize)> = names
        .iter()
        .filter(|n| seen.insert(**n)) // a column asked for twice is read once
        .map(|n| col(n).map(|i| (n.to_string(), i)))
        .collect::<anyhow::Result<_>>()?;
    let inputs: Vec<Vec<usize>> = derived
        .iter()
        .map(|d| d.inputs.iter().map(|n| col(n)).collect())
        .collect::<anyhow::Result<_>>()?;
    let every = rows.div_ceil((max_points / 2).max(1)).max(1);
    let out_names: Vec<String> = (idx.iter().map(|(n, _)| n.clone()))
        .chain(derived.iter().map(|d| d.name.to_string()))
        .collect();
    let mut buckets: Vec<MinMax> = out_names.iter().map(|n| MinMax::new(n == "t_s")).collect();
    let mut out: HashMap<String, Vec<f64>> =
        out_names.iter().map(|n| (n.clone(), Vec::new())).collect();
    let (mut row, mut vals) = (Vec::new(), Vec::new());
    let mut k = 0;
    let flush = |buckets: &mut [MinMax], out: &mut HashMap<String, Vec<f64>>| {
        for (n, b) in out_names.iter().zip(buckets.iter_mut()) {
            if let Some((lo, hi)) = b.take() {
                out.get_mut(n).unwrap().extend([lo, hi]);
            }
        }
    };
    while r.next_row(&mut row)?.is_some() {
        for ((_, i), b) in idx.iter().zip(buckets.iter_mut()) {
            b.push(row[*i]);
        }
        for ((d, ins), b) in derived.iter().zip(&inputs).zip(&mut buckets[idx.len()..]) {
            vals.clear();
            vals.extend(ins.iter().map(|i| row[*i]));
            b.push((d.f)(&vals));
        }
        k += 1;
        if k % every == 0 {
            flush(&mut buckets, &mut out);
        }
    }
    flush(&mut buckets, &mut out);
    if k == 0 {
        return Err(crate::error::Error::input(format!(
            "{}: a header and no rows",
            path.display()
        ))
        .into());
    }
    Ok(out)
}

/// One column's bucket: its minimum and maximum (NaN only if every value is), or for the
/// time column its first and last value.
#[derive(Debug, Clone)]
pub struct MinMax {
    time: bool,
    lo: f64,
    hi: f64,
    n: usize,
}

impl MinMax {
    pub fn new(time: bool) -> MinMax {
        MinMax {
            time,
            lo: f64::NAN,
            hi: f64::NAN,
            n: 0,
        }
    }

    pub fn push(&mut self, v: f64) {
        if self.time {
            if self.n == 0 {
                self.lo = v;
            }
            self.hi = v;
        } else {
            // f64::min/max keep the number against a NaN
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
        self.n += 1;
    }

    /// The bucket's pair, and a fresh bucket.
    pub fn take(&mut self) -> Option<(f64, f64)> {
        let out = (self.n > 0).then_some((self.lo, self.hi));
        *self = MinMax::new(self.time);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::MinMax;

    /// A one-sample spike in a bucket of 10 survives as the bucket's maximum (every N-th
    /// sampling drew the tips' 4.4 kN impact as about 2 kN); time keeps first and last.
    #[test]
    fn buckets_keep_the_peaks() {
        let (mut y, mut t) = (MinMax::new(false), MinMax::new(true));
        for k in 0..10 {
            y.push(if k == 7 { 4427.0 } else { 500.0 - k as f64 });
            t.push(k as f64 * 1e-3);
        }
        assert_eq!(y.take(), Some((491.0, 4427.0)));
        assert_eq!(t.take(), Some((0.0, 9.0 * 1e-3)));
        assert_eq!(y.take(), None);
        y.push(f64::NAN);
        y.push(3.0);
        assert_eq!(y.take(), Some((3.0, 3.0)));
    }
}
