//! DeepLabCut's per-node tables as CSV (Mathis et al. 2018, Nat. Neurosci. 21:1281; Lauer et al.
//! 2022, Nat. Methods 19:496): the positions of labelled body parts in every frame, read so that a
//! whisker labelled as a chain of nodes becomes a centre line that vibrissa measures.
//!
//! Layout (what `deeplabcut.analyze_videos(..., save_as_csv=True)` writes, pandas' multi-index
//! header): a first column of frame numbers, then three columns per body part; the header rows
//! - `scorer`, the network's name repeated;
//! - `individuals`, the animal of each column (multi-animal projects only; unique body parts are
//!   under `single`);
//! - `bodyparts`, the node's name;
//! - `coords`, `x`, `y`, `likelihood`;
//!
//! then one row per frame: pixels (pixel centres at integer coordinates, x = column, y = row), the
//! likelihood in [0, 1]. An empty field (a node that a multi-animal tracker did not assign) reads as
//! missing. A table without `likelihood` columns (labelled data) has every node at likelihood 1.
//!
//! Not read: DeepLabCut's HDF5 tables (`.h5`; `pandas.read_hdf(path).to_csv(...)` writes this CSV),
//! and the labelled-data CSVs whose index is an image path rather than a frame number.

use crate::error::IoError;
use std::path::Path;

/// One node (body part) of one animal: its positions and likelihoods, one per row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct DlcNode {
    /// The animal (multi-animal tables), None in a single-animal table.
    pub individual: Option<String>,
    /// The body part's name.
    pub bodypart: String,
    /// Columns (pixels); NaN where missing.
    pub x: Vec<f64>,
    /// Rows (pixels); NaN where missing.
    pub y: Vec<f64>,
    /// Likelihoods in [0, 1] (1 where the table has none; NaN where missing).
    pub likelihood: Vec<f64>,
}

/// A DeepLabCut table: the scorer, the frame number of each row and the nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct DlcTable {
    /// The network that labelled the frames.
    pub scorer: String,
    /// The frame number of each row (the table's index).
    pub frames: Vec<u64>,
    /// The nodes, in the table's column order.
    pub nodes: Vec<DlcNode>,
}

/// The nodes of a whisker, base first.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NodeChain {
    /// These body parts, in this order.
    Names(Vec<String>),
    /// The body parts named PREFIX followed by a whole number (`w1_0`, `w1_1`, … for `w1_`), in
    /// numeric order.
    Prefix(String),
}

impl NodeChain {
    /// `a,b,c` (two or more names, base first) or a prefix such as `w1_`.
    pub fn parse(text: &str) -> NodeChain {
        if text.contains(',') {
            NodeChain::Names(text.split(',').map(|s| s.trim().to_string()).collect())
        } else {
            NodeChain::Prefix(text.trim().to_string())
        }
    }
}

impl std::fmt::Display for NodeChain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NodeChain::Names(n) => write!(f, "{}", n.join(",")),
            NodeChain::Prefix(p) => write!(f, "{p}<number>"),
        }
    }
}

/// Reads a DeepLabCut CSV table (single- or multi-animal header).
///
/// # Errors
/// [`IoError::Os`] when the file cannot be read; [`IoError::Format`] naming the row and column of
/// a header that is not DeepLabCut's, a body part without both x and y, an index that is not a frame
/// number, or a field that is not a number.
pub fn read_dlc_csv(path: &Path) -> Result<DlcTable, IoError> {
    let file = std::fs::File::open(path).map_err(|e| IoError::os(path, e))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(std::io::BufReader::new(file));
    let fmt = |detail: String| IoError::Format {
        path: path.to_path_buf(),
        detail,
    };
    let mut records = reader.records();
    let mut next_header = |what: &str| -> Result<Vec<String>, IoError> {
        match records.next() {
            Some(Ok(r)) => Ok(r.iter().map(str::to_string).collect()),
            Some(Err(e)) => Err(fmt(e.to_string())),
            None => Err(fmt(format!(
                "ends before the {what} header row of a DeepLabCut table"
            ))),
        }
    };
    let layout = "a DeepLabCut table starts with the rows scorer, [individuals,] bodyparts, coords";
    let scorer_row = next_header("scorer")?;
    if scorer_row.first().map(String::as_str) != Some("scorer") {
        return Err(fmt(format!(
            "row 1 starts with '{}', not 'scorer': {layout}",
            scorer_row.first().map_or("", String::as_str)
        )));
    }
    let mut second = next_header("bodyparts")?;
    let individuals = if second.first().map(String::as_str) == Some("individuals") {
        let i = second;
        second = next_header("bodyparts")?;
        Some(i)
    } else {
        None
    };
    let header_rows = if individuals.is_some() { 4 } else { 3 };
    let bodyparts = second;
    if bodyparts.first().map(String::as_str) != Some("bodyparts") {
        return Err(fmt(format!(
            "row {} starts with '{}', not 'bodyparts': {layout}",
            header_rows - 1,
            bodyparts.first().map_or("", String::as_str)
        )));
    }
    let coords = next_header("coords")?;
    if coords.first().map(String::as_str) != Some("coords") {
        return Err(fmt(format!(
            "row {header_rows} starts with '{}', not 'coords': {layout}",
            coords.first().map_or("", String::as_str)
        )));
    }
    let width = coords.len();
    let short = [&scorer_row, &bodyparts]
        .into_iter()
        .chain(individuals.as_ref())
        .any(|r| r.len() != width);
    if short || width < 3 {
        return Err(fmt(format!(
            "the header rows do not have the same number of columns, or no body part \
             ({layout}, then x, y[, likelihood] per body part)"
        )));
    }
    // Columns grouped by (individual, bodypart), in order of first appearance.
    struct Group {
        individual: Option<String>,
        bodypart: String,
        x: Option<usize>,
        y: Option<usize>,
        likelihood: Option<usize>,
    }
    let mut groups: Vec<Group> = Vec::new();
    for j in 1..width {
        let ind = individuals.as_ref().map(|r| r[j].clone());
        let bp = bodyparts[j].clone();
        let k = match groups
            .iter()
            .position(|g| g.individual == ind && g.bodypart == bp)
        {
            Some(k) => k,
            None => {
                groups.push(Group {
                    individual: ind,
                    bodypart: bp,
                    x: None,
                    y: None,
                    likelihood: None,
                });
                groups.len() - 1
            }
        };
        let g = &mut groups[k];
        let slot = match coords[j].as_str() {
            "x" => &mut g.x,
            "y" => &mut g.y,
            "likelihood" => &mut g.likelihood,
            other => {
                return Err(fmt(format!(
                    "row {header_rows}, column {}: coordinate '{other}' is not x, y or likelihood",
                    j + 1
                )));
            }
        };
        if slot.replace(j).is_some() {
            return Err(fmt(format!(
                "body part {} has two '{}' columns",
                g.bodypart, coords[j]
            )));
        }
    }
    if let Some(g) = groups.iter().find(|g| g.x.is_none() || g.y.is_none()) {
        return Err(fmt(format!(
            "body part {} lacks an x or a y column",
            g.bodypart
        )));
    }
    let mut frames = Vec::new();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); width];
    for (r, record) in records.enumerate() {
        let line = r + header_rows + 1;
        let record = record.map_err(|e| fmt(e.to_string()))?;
        if record.len() == 1 && record[0].is_empty() {
            continue;
        }
        if record.len() != width {
            return Err(fmt(format!(
                "row {line} has {} fields, the header {width}",
                record.len()
            )));
        }
        let index = &record[0];
        let frame = index
            .parse::<u64>()
            .ok()
            .or_else(|| {
                index
                    .parse::<f64>()
                    .ok()
                    .filter(|v| *v >= 0.0 && v.fract() == 0.0 && *v < 9e15)
                    .map(|v| v as u64)
            })
            .ok_or_else(|| {
                fmt(format!(
                    "row {line}: the index '{index}' is not a frame number (labelled-data tables, \
                     indexed by image, are not read)"
                ))
            })?;
        frames.push(frame);
        for (j, col) in columns.iter_mut().enumerate().skip(1) {
            let field = &record[j];
            let v = if field.is_empty() || field.eq_ignore_ascii_case("nan") {
                f64::NAN
            } else {
                field.parse::<f64>().map_err(|_| {
                    fmt(format!(
                        "row {line}, column {}: '{field}' is not a number",
                        j + 1
                    ))
                })?
            };
            col.push(v);
        }
    }
    let n = frames.len();
    let nodes = groups
        .into_iter()
        .map(|g| DlcNode {
            individual: g.individual,
            bodypart: g.bodypart,
            x: std::mem::take(&mut columns[g.x.unwrap_or(0)]),
            y: std::mem::take(&mut columns[g.y.unwrap_or(0)]),
            likelihood: match g.likelihood {
                Some(l) => std::mem::take(&mut columns[l]),
                None => vec![1.0; n],
            },
        })
        .collect();
    Ok(DlcTable {
        scorer: scorer_row.get(1).cloned().unwrap_or_default(),
        frames,
        nodes,
    })
}

impl DlcTable {
    /// The animals of a multi-animal table, in order of first appearance (empty for one animal).
    pub fn individuals(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for n in &self.nodes {
            if let Some(i) = n.individual.as_deref()
                && !out.contains(&i)
            {
                out.push(i);
            }
        }
        out
    }

    /// The indices (into `nodes`) of a whisker's chain, base first, of `individual` (required when
    /// the chain's body parts belong to more than one animal). `origin` names the file in errors.
    ///
    /// # Errors
    /// [`IoError::Format`] naming a body part that is not in the table (and listing those that
    /// are), a prefix that matches fewer than two numbered body parts, a chain of fewer than two
    /// nodes, or a chain found under several animals without `individual`.
    pub fn chain(
        &self,
        chain: &NodeChain,
        individual: Option<&str>,
        origin: &Path,
    ) -> Result<Vec<usize>, IoError> {
        let fmt = |detail: String| IoError::Format {
            path: origin.to_path_buf(),
            detail,
        };
        if let Some(i) = individual
            && !self.individuals().contains(&i)
        {
            return Err(fmt(format!(
                "no individual '{i}' (individuals: {})",
                self.individuals().join(", ")
            )));
        }
        let of_animal = |n: &DlcNode| individual.is_none_or(|i| n.individual.as_deref() == Some(i));
        let mut names: Vec<&str> = Vec::new();
        for n in self.nodes.iter().filter(|n| of_animal(n)) {
            if !names.contains(&n.bodypart.as_str()) {
                names.push(&n.bodypart);
            }
        }
        let wanted: Vec<String> = match chain {
            NodeChain::Names(v) => {
                if let Some(m) = v.iter().find(|m| !names.contains(&m.as_str())) {
                    return Err(fmt(format!(
                        "no body part '{m}' (body parts: {})",
                        names.join(", ")
                    )));
                }
                v.clone()
            }
            NodeChain::Prefix(p) => {
                let mut numbered: Vec<(u64, &str)> = names
                    .iter()
                    .filter_map(|n| {
                        let rest = n.strip_prefix(p.as_str())?;
                        if rest.is_empty() || !rest.bytes().all(|b| b.is_ascii_digit()) {
                            return None;
                        }
                        rest.parse::<u64>().ok().map(|k| (k, *n))
                    })
                    .collect();
                numbered.sort();
                numbered.iter().map(|(_, n)| n.to_string()).collect()
            }
        };
        if wanted.len() < 2 {
            return Err(fmt(format!(
                "the whisker {chain} has {} node(s) in the table, at least 2 are needed (body \
                 parts: {})",
                wanted.len(),
                names.join(", ")
            )));
        }
        let mut out = Vec::with_capacity(wanted.len());
        for w in &wanted {
            let found: Vec<usize> = (0..self.nodes.len())
                .filter(|&k| of_animal(&self.nodes[k]) && &self.nodes[k].bodypart == w)
                .collect();
            match found.as_slice() {
                [k] => out.push(*k),
                _ => {
                    return Err(fmt(format!(
                        "body part {w} belongs to several individuals ({}): choose one",
                        found
                            .iter()
                            .filter_map(|&k| self.nodes[k].individual.as_deref())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                }
            }
        }
        Ok(out)
    }

    /// The points of a chain in row `row`, base first: the nodes whose likelihood is at least
    /// `min_likelihood` and whose position is known, the others dropped.
    pub fn polyline(
        &self,
        chain: &[usize],
        row: usize,
        min_likelihood: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        chain
            .iter()
            .map(|&k| &self.nodes[k])
            .filter(|n| {
                n.likelihood[row] >= min_likelihood && n.x[row].is_finite() && n.y[row].is_finite()
            })
            .map(|n| (n.x[row], n.y[row]))
            .unzip()
    }
}

/// Measures, in every frame of `table` (read from `path`), each whisker given as a chain of node
/// indices ([`DlcTable::chain`]), nodes under `min_likelihood` dropped: one row per frame, one
/// [`vibrissa::trace::Traced`] per chain (lost where fewer than two nodes remain), and the count of
/// dropped nodes per chain.
///
/// # Errors
/// [`IoError::Format`] naming the frame and whisker of a curve that cannot be measured.
pub fn measure_chains(
    path: &Path,
    table: &DlcTable,
    chains: &[Vec<usize>],
    min_likelihood: f64,
    options: &vibrissa::trace::MeasureOptions,
) -> Result<(Vec<Vec<vibrissa::trace::Traced>>, Vec<usize>), IoError> {
    use vibrissa::trace::{Traced, measure_polyline};
    let mut dropped = vec![0usize; chains.len()];
    let mut rows = Vec::with_capacity(table.frames.len());
    for (r, &f) in table.frames.iter().enumerate() {
        let mut row = Vec::with_capacity(chains.len());
        for (k, chain) in chains.iter().enumerate() {
            let (x, y) = table.polyline(chain, r, min_likelihood);
            dropped[k] += chain.len() - x.len();
            if x.len() < 2 {
                row.push(Traced::lost());
                continue;
            }
            let t = measure_polyline(&x, &y, options).map_err(|e| IoError::Format {
                path: path.to_path_buf(),
                detail: format!("frame {f}, whisker {k}: {e}"),
            })?;
            row.push(t);
        }
        rows.push(row);
    }
    Ok((rows, dropped))
}
